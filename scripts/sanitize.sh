#!/usr/bin/env bash
# Builds micpdem with AddressSanitizer and UndefinedBehaviorSanitizer into build-sanitize/ and
# runs the unit tests (C++ and command line) and a few short verification tests there. Any
# sanitizer report stops the process with an error, so a clean run is a passing run
# (docs/reliability.md). Usage: scripts/sanitize.sh [extra ctest arguments]
# JOBS (default 2) sets the build and test parallelism.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${JOBS:-2}
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
# -O1: fast enough to run the tests, still precise stack traces. No Python module: its tests
# would load the sanitized library into an unsanitized interpreter.
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DCMAKE_CXX_FLAGS="$sanitize" \
  -DCMAKE_EXE_LINKER_FLAGS="$sanitize" -DMICPDEM_PYTHON=OFF -DMICPDEM_TEST_TIMEOUT_SCALE=4
cmake --build build-sanitize -j"$jobs" --target micpdem unit_tests verification_tests

# Leaks are reported too; halt at the first report of any kind.
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_leaks=1:strict_string_checks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export OMP_WAIT_POLICY=PASSIVE
# The unit label (C++ unit tests and the command-line checks: bad input, reliability, sweeps,
# fuzz) and short verification cases of the contact law, bonds, clumps and determinism.
verification='^(ElasticNormalImpact|FreeFall|ObliqueImpact|RollingResistance|SlidingToRolling|Bond|WallBond|Clump|Determinism|WallTorque|PrescribedMotion)\.'
# Both sets run whatever the first gives, then the script fails if either did.
status=0
ctest --test-dir build-sanitize -j"$jobs" --output-on-failure -L unit -E '^cli_report_chromium$' "$@" ||
  status=1
ctest --test-dir build-sanitize -j"$jobs" --output-on-failure -R "$verification" "$@" || status=1
if [ "$status" != 0 ]; then
  echo "sanitize: failures above" >&2
  exit 1
fi
echo "sanitize: clean"
