#!/usr/bin/env bash
# Configures and builds micpdem (Release, Ninja) into build/; the program is build/micpdem.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build
