cmake_minimum_required(VERSION 3.25)
project(micpdem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O3 without -march=native and without -ffast-math: the same binary gives the same bits on any
# x86-64 machine; -ffp-contract=off keeps compilers and targets with FMA from fusing
# multiply-adds differently between builds.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O3 -g -DNDEBUG")
add_compile_options(-ffp-contract=off)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)

# The revision recorded in summary.json: written now, so that the header exists at configure
# time, and again at every build (cmake/write_version.cmake), so that a rebuild after a commit
# records that commit.
set(MICPDEM_VERSION_ARGS -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DIN=${CMAKE_SOURCE_DIR}/src/core/version.hpp.in
    -DOUT=${CMAKE_BINARY_DIR}/generated/micpdem/version.hpp
    -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} ${MICPDEM_VERSION_ARGS})
add_custom_target(micpdem_version
  COMMAND ${CMAKE_COMMAND} ${MICPDEM_VERSION_ARGS}
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/micpdem/version.hpp
  COMMENT "git revision -> version.hpp")

file(GLOB_RECURSE MICPDEM_CORE_SOURCES CONFIGURE_DEPENDS
     src/core/*.cpp src/particles/*.cpp src/materials/*.cpp src/walls/*.cpp src/neighbor/*.cpp
     src/contact/*.cpp src/bonds/*.cpp src/integrate/*.cpp src/sim/*.cpp src/io/*.cpp
     src/clumps/*.cpp src/sample/*.cpp src/lab/*.cpp src/damage/*.cpp src/run/*.cpp)
add_library(micpdem_core STATIC ${MICPDEM_CORE_SOURCES})
add_dependencies(micpdem_core micpdem_version)
target_include_directories(micpdem_core PUBLIC src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(micpdem_core PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen tomlplusplus::tomlplusplus
                                          nlohmann_json::nlohmann_json fmt::fmt)
target_compile_options(micpdem_core PRIVATE -Wall -Wextra -Wpedantic)
# Position-independent, for the Python module (python/, a shared object) that links the same
# library as the program; no semantic interposition, so the compiler inlines as it does without.
set_target_properties(micpdem_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(micpdem_core PRIVATE -fno-semantic-interposition)

# The unit cell (src/unitcell/): finite elements of two grains and their calcite bridge. Debian's
# libgmsh-dev and libsuitesparse-dev ship no CMake configs, hence find_path/find_library.
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(lib cholmod umfpack amd colamd suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND SUITESPARSE_LIBRARIES ${SUITESPARSE_${lib}_LIBRARY})
endforeach()
file(GLOB MICPDEM_UNITCELL_SOURCES CONFIGURE_DEPENDS src/unitcell/*.cpp)
add_library(micpdem_unitcell STATIC ${MICPDEM_UNITCELL_SOURCES})
target_include_directories(micpdem_unitcell PUBLIC src ${GMSH_INCLUDE_DIR} ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(micpdem_unitcell PUBLIC micpdem_core ${GMSH_LIBRARY} ${SUITESPARSE_LIBRARIES}
                                              ${CMAKE_DL_LIBS})
target_compile_options(micpdem_unitcell PRIVATE -Wall -Wextra -Wpedantic)

# Calibration (src/calibration/): NLopt's derivative-free methods. Debian's libnlopt-cxx-dev
# ships a CMake config under a name that clashes with the C library's, hence find_path/find_library.
find_path(NLOPT_INCLUDE_DIR nlopt.hpp REQUIRED)
find_library(NLOPT_CXX_LIBRARY nlopt_cxx REQUIRED)
file(GLOB MICPDEM_CALIBRATION_SOURCES CONFIGURE_DEPENDS src/calibration/*.cpp)
add_library(micpdem_calibration STATIC ${MICPDEM_CALIBRATION_SOURCES})
target_include_directories(micpdem_calibration PUBLIC src ${NLOPT_INCLUDE_DIR})
target_link_libraries(micpdem_calibration PUBLIC micpdem_core ${NLOPT_CXX_LIBRARY})
target_compile_options(micpdem_calibration PRIVATE -Wall -Wextra -Wpedantic)

# The HTML report (src/report/): inline SVG, no dependency beyond the core.
file(GLOB MICPDEM_REPORT_SOURCES CONFIGURE_DEPENDS src/report/*.cpp)
add_library(micpdem_report STATIC ${MICPDEM_REPORT_SOURCES})
target_include_directories(micpdem_report PUBLIC src)
target_link_libraries(micpdem_report PUBLIC micpdem_core)
target_compile_options(micpdem_report PRIVATE -Wall -Wextra -Wpedantic)

file(GLOB MICPDEM_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_executable(micpdem ${MICPDEM_APP_SOURCES})
target_link_libraries(micpdem PRIVATE micpdem_core micpdem_unitcell micpdem_calibration micpdem_report
                              CLI11::CLI11)
target_compile_options(micpdem PRIVATE -Wall -Wextra -Wpedantic)
# The program sits at build/micpdem, where the README and the scripts expect it.
set_target_properties(micpdem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# The Python module micpdem (pybind11; docs/python.md) and its pytest suite.
option(MICPDEM_PYTHON "Build the Python module (needs pybind11-dev, python3-dev, python3-numpy)" ON)
if(MICPDEM_PYTHON)
  add_subdirectory(python)
endif()
