find_package(GTest REQUIRED)
include(GoogleTest)

# Sanitizer builds (scripts/sanitize.sh) run several times slower: their long CLI tests get this
# factor on their time limits.
set(MICPDEM_TEST_TIMEOUT_SCALE 1 CACHE STRING "Factor on the time limits of the long CLI tests")
math(EXPR MICPDEM_LONG_TIMEOUT "300 * ${MICPDEM_TEST_TIMEOUT_SCALE}")

function(micpdem_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE micpdem_core micpdem_unitcell micpdem_calibration micpdem_report
                        GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE MICPDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # One OpenMP thread unless a test asks for more (ctest -j2 runs two tests at once); passive
  # waiting so that a multi-threaded test does not spin against its neighbour.
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE"
                       DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB UNIT_TESTS CONFIGURE_DEPENDS unit/*.cpp)
micpdem_test(unit_tests unit ${UNIT_TESTS})
file(GLOB VERIFICATION_TESTS CONFIGURE_DEPENDS verification/*.cpp)
micpdem_test(verification_tests verification ${VERIFICATION_TESTS})

add_test(NAME cli_bad_scenario COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_scenario_test.sh $<TARGET_FILE:micpdem>)
set_tests_properties(cli_bad_scenario PROPERTIES LABELS unit)
add_test(NAME cli_reliability COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/reliability_test.sh $<TARGET_FILE:micpdem>)
set_tests_properties(cli_reliability PROPERTIES LABELS unit)
# Checkpoint and restart (docs/reliability.md): one CTest per case, each under a minute.
foreach(case ucs triaxial heap refusals signal)
  add_test(NAME cli_restart_${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/restart_test.sh $<TARGET_FILE:micpdem>
                   ${CMAKE_CURRENT_SOURCE_DIR}/cli ${case})
  set_tests_properties(cli_restart_${case} PROPERTIES LABELS unit TIMEOUT ${MICPDEM_LONG_TIMEOUT}
                       ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
endforeach()
add_test(NAME cli_bond_weight COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bond_weight_test.sh $<TARGET_FILE:micpdem> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(cli_bond_weight PROPERTIES LABELS unit)
# The source's layout: no include cycle between folders, no function over 150 lines.
add_test(NAME source_include_layers COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/include_layers.py ${PROJECT_SOURCE_DIR}/src)
add_test(NAME source_function_lengths COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/function_lengths.py --over 150 ${PROJECT_SOURCE_DIR}/src)
set_tests_properties(source_include_layers source_function_lengths PROPERTIES LABELS unit)
# The study's prediction templates load for any level and pressure.
add_test(NAME study_templates COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/study_templates_test.sh $<TARGET_FILE:micpdem> ${PROJECT_SOURCE_DIR})
set_tests_properties(study_templates PROPERTIES LABELS unit)
# [bonds.table_scale]: multipliers on a level table's columns.
add_test(NAME cli_table_scale COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/table_scale_test.sh $<TARGET_FILE:micpdem> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(cli_table_scale PROPERTIES LABELS unit)
# --set KEY=VALUE overrides on run and check.
add_test(NAME cli_set_override COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/set_override_test.sh $<TARGET_FILE:micpdem> ${CMAKE_CURRENT_SOURCE_DIR}/cli/ucs_small.toml)
set_tests_properties(cli_set_override PROPERTIES LABELS unit)
# Seeded mutation fuzz of the scenario loader: crashes, hangs, exit codes, files after exit 2.
add_test(NAME cli_scenario_fuzz
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/scenario_fuzz.py $<TARGET_FILE:micpdem>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_scenario_fuzz PROPERTIES LABELS unit TIMEOUT ${MICPDEM_LONG_TIMEOUT}
                     ENVIRONMENT "OMP_NUM_THREADS=1")

# The shipped examples run end to end (the default pour shortened; the bonded column in full).
add_test(NAME example_pour
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/example_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_SOURCE_DIR}/examples/01_pour/pour.toml --max-steps 5000)
add_test(NAME example_pour_hertz
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/example_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_SOURCE_DIR}/examples/01_pour/pour_hertz.toml --max-steps 5000)
add_test(NAME example_bonded_column_graded6
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/example_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_SOURCE_DIR}/examples/05_bonded_column/graded6.toml)
add_test(NAME example_sample_small_column
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sample_example_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_SOURCE_DIR}/examples/02_samples/small_column.toml)
add_test(NAME example_sample_column_triads
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sample_example_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_SOURCE_DIR}/examples/02_samples/column_triads.toml)
add_test(NAME ucs_small_bonded_column
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/ucs_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/cli/ucs_small.toml)
set_tests_properties(ucs_small_bonded_column PROPERTIES LABELS verification
                     ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
add_test(NAME bond_moment_outputs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bond_outputs_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/cli/bond_moment_break.toml)
set_tests_properties(bond_moment_outputs PROPERTIES LABELS verification)
add_test(NAME triaxial_small_loose_sample
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/triaxial_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/cli/triaxial_small.toml)
set_tests_properties(triaxial_small_loose_sample PROPERTIES LABELS verification
                     ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
add_test(NAME slump_small_box
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/slump_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/cli/slump_small.toml)
set_tests_properties(slump_small_box PROPERTIES LABELS verification
                     ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
add_test(NAME example_heap_small
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/heap_example_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_SOURCE_DIR}/examples/03_heap/heap_small.toml)
set_tests_properties(example_heap_small PROPERTIES LABELS examples
                     ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
set_tests_properties(example_sample_small_column example_sample_column_triads
                     PROPERTIES LABELS examples ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
set_tests_properties(example_pour example_pour_hertz example_bonded_column_graded6 PROPERTIES LABELS examples
                     ENVIRONMENT "OMP_NUM_THREADS=1")

# Lab tools: plots (docs/plots.md), the Mohr-Coulomb fit (docs/mohr-coulomb.md), sweeps
# (docs/sweep.md) on a tiny scenario, and the friction sweep example (issue acceptance test: the
# heap angle rises with friction).
add_test(NAME cli_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_test.sh $<TARGET_FILE:micpdem>)
set_tests_properties(cli_sweep PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME cli_mohr_coulomb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mohr_coulomb_test.sh $<TARGET_FILE:micpdem>)
add_test(NAME cli_plot COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/plot_test.sh $<TARGET_FILE:micpdem>)
set_tests_properties(cli_mohr_coulomb cli_plot PROPERTIES LABELS unit)
add_test(NAME example_sweep_heap_friction
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_heap_friction_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_SOURCE_DIR}/examples/09_sweep/heap_friction_sweep.toml)
set_tests_properties(example_sweep_heap_friction PROPERTIES LABELS examples
                     ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
add_test(NAME damage_ucs_small
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/damage_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/cli/ucs_damage_small.toml)
set_tests_properties(damage_ucs_small PROPERTIES LABELS verification
                     ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
# Unit cell mesh convergence: minutes, label validation (not in the default -LE validation run).
micpdem_test(unitcell_validation_tests validation validation/unitcell_mesh_convergence_test.cpp)
add_test(NAME cli_unitcell_bad_config
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/unitcell_bad_config_test.sh $<TARGET_FILE:micpdem>)
set_tests_properties(cli_unitcell_bad_config PROPERTIES LABELS unit)
add_test(NAME cli_unitcell_reproducible
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/unitcell_reproducible_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_unitcell_reproducible PROPERTIES LABELS verification
                     ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
# Issue acceptance: the high-cementation UCS with the unit cell's bonds fails and is classified.
add_test(NAME example_damage_ucs_graded9
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/damage_example_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_SOURCE_DIR}/examples/08_damage/ucs_graded9.toml)
set_tests_properties(example_damage_ucs_graded9 PROPERTIES LABELS examples
                     ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
# A DEM scenario with the unit-cell bond table instead of the default one (smoke test).
add_test(NAME example_unitcell_table
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/unitcell_table_example_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_SOURCE_DIR}/examples/11_unitcell/ucs_unitcell_table.toml)
set_tests_properties(example_unitcell_table PROPERTIES LABELS examples ENVIRONMENT "OMP_NUM_THREADS=1")
# Calibration (docs/calibration.md): bad calibration files, and the synthetic recovery with a
# killed and resumed run (30-90 s on 2 cores).
add_test(NAME cli_calibrate_bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/calibrate_bad_input_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_calibrate_bad_input PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME calibrate_synthetic_recovery
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/calibrate_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(calibrate_synthetic_recovery PROPERTIES LABELS calibration
                     ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
# SIGTERM / SIGINT to calibrate and sweep: forwarded, whole rows only, exit 128 + signal, resume.
add_test(NAME cli_calibrate_signal
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/calibrate_signal_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_calibrate_signal PROPERTIES LABELS calibration TIMEOUT ${MICPDEM_LONG_TIMEOUT}
                     ENVIRONMENT "OMP_NUM_THREADS=1")
# The HTML report renders in headless Chromium (Debian chromium, scripts/install-deps.sh);
# the screenshot is kept in build/tests/report_screenshot/.
add_test(NAME cli_report_chromium
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/report_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report_screenshot)
set_tests_properties(cli_report_chromium PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME cli_sweep_seeds
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_seeds_test.sh $<TARGET_FILE:micpdem>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_sweep_seeds PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=1")

# Reproduction of the study's experiments (docs/reproduction.md): one small stage rerun against
# stored numbers. Labels reproduction and validation: not in the default test command.
add_test(NAME reproduction_triaxial_loose
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reproduction/triaxial_loose_test.sh $<TARGET_FILE:micpdem> ${CMAKE_SOURCE_DIR})
set_tests_properties(reproduction_triaxial_loose PROPERTIES LABELS "reproduction;validation" TIMEOUT 1200)
add_test(NAME reproduction_ucs_stage
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reproduction/ucs_stage_test.sh $<TARGET_FILE:micpdem> ${CMAKE_SOURCE_DIR})
set_tests_properties(reproduction_ucs_stage PROPERTIES LABELS "reproduction;validation" TIMEOUT 1200)
