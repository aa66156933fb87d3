cmake_minimum_required(VERSION 3.20)
project(molsph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MOLSPH_BUILD_TESTS "Build the Boost.Test suite" ON)
option(MOLSPH_NATIVE "Optimise for the build machine (-march=native)" ON)
option(MOLSPH_OPENMP "Parallelise the right-hand side with OpenMP" ON)
option(MOLSPH_FUZZ "Build the libFuzzer target for the input parsers (clang)" OFF)
option(MOLSPH_MPI "Distribute the right-hand side over MPI ranks (mpirun -n N molsph run ...) when MPI is found" ON)
option(MOLSPH_PCH "Precompile the heavy third-party headers (Eigen, fmt, Boost.Test) per target" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Dependencies: Debian 12 packages, all found through their CMake configs. Nothing vendored.
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS arkode cvode nvecserial sunnonlinsolfixedpoint)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
if(MOLSPH_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()
# MPI is optional: without it (not found, or MOLSPH_MPI=OFF, as in the sanitizer preset) molsph
# builds, tests and runs as a world of one rank (src/core/mpi_world.cpp).
set(MOLSPH_HAVE_MPI OFF)
if(MOLSPH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(MOLSPH_HAVE_MPI ON)
  else()
    message(STATUS "MPI not found: molsph runs on one rank (install libopenmpi-dev for mpirun)")
  endif()
endif()

# Python with matplotlib for the experiments' figures: Debian's interpreter, never the first on PATH.
find_program(MOLSPH_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)

add_library(molsph_warnings INTERFACE)
target_compile_options(molsph_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual
  # GCC 12 false positives at -O3 inside libstdc++ and Eigen's AVX-512 code, not in molsph's:
  # -Wrestrict on std::string concatenation (GCC bug 105329) and -Wmaybe-uninitialized in
  # avx512fintrin.h. The sanitizer preset and the tests cover what these would catch.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict -Wno-maybe-uninitialized>
  # Without OpenMP (the sanitizer preset) the parallel-for pragmas are meant to be ignored.
  $<$<NOT:$<BOOL:${MOLSPH_OPENMP}>>:-Wno-unknown-pragmas>)

add_library(molsph_flags INTERFACE)
target_compile_options(molsph_flags INTERFACE $<$<CONFIG:Release>:-O3 -fno-math-errno>)
if(MOLSPH_NATIVE)
  target_compile_options(molsph_flags INTERFACE $<$<CONFIG:Release,RelWithDebInfo>:-march=native>)
endif()

# The commit is stamped at build time (cmake/write_git_commit.cmake) into a generated source, so
# that a binary rebuilt after a commit does not report the commit of the last configure.
set(MOLSPH_GIT_COMMIT_SOURCE ${CMAKE_BINARY_DIR}/generated/git_commit.cpp)
add_custom_target(molsph_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${MOLSPH_GIT_COMMIT_SOURCE}
          -P ${CMAKE_SOURCE_DIR}/cmake/write_git_commit.cmake
  BYPRODUCTS ${MOLSPH_GIT_COMMIT_SOURCE}
  COMMENT "Stamping the git commit"
  VERBATIM)

file(GLOB_RECURSE MOLSPH_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
list(FILTER MOLSPH_CORE_SOURCES EXCLUDE REGEX "/src/app/")
add_library(molsph_core STATIC ${MOLSPH_CORE_SOURCES} ${MOLSPH_GIT_COMMIT_SOURCE})
add_dependencies(molsph_core molsph_git_commit)
target_include_directories(molsph_core PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(molsph_core
  PUBLIC SUNDIALS::arkode SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunnonlinsolfixedpoint Eigen3::Eigen nanoflann::nanoflann
         fmt::fmt tomlplusplus::tomlplusplus molsph_flags
         $<$<BOOL:${MOLSPH_OPENMP}>:OpenMP::OpenMP_CXX>
  PRIVATE molsph_warnings $<$<BOOL:${MOLSPH_HAVE_MPI}>:MPI::MPI_CXX>)
# Only the one file that talks to MPI sees its headers (core/mpi_world.hpp).
if(MOLSPH_HAVE_MPI)
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/core/mpi_world.cpp PROPERTIES COMPILE_DEFINITIONS MOLSPH_HAVE_MPI)
endif()
target_compile_definitions(molsph_core PUBLIC
  MOLSPH_VERSION="${PROJECT_VERSION}"
  MOLSPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  $<$<BOOL:${MOLSPH_OPENMP}>:MOLSPH_HAVE_OPENMP>)

# Every translation unit parses Eigen, fmt and the standard headers; precompiled once per target
# they cost one parse instead of one per file. On in the sanitizer preset (CI's slowest build), off
# by default: at -O3, GCC 12 reports its std::string operator+ false positives (-Wstringop-overflow,
# -Warray-bounds, 27-30 of them, all inside libstdc++) for headers read from a precompiled header,
# and the release build stays warning-free without switching those warnings off. Each file still
# includes what it uses: both settings build.
set(MOLSPH_PRECOMPILED_HEADERS <algorithm> <cmath> <filesystem> <memory> <string> <utility> <vector>
  <Eigen/Core> <fmt/format.h>)
if(MOLSPH_PCH)
  target_precompile_headers(molsph_core PRIVATE ${MOLSPH_PRECOMPILED_HEADERS})
endif()

add_executable(molsph src/app/main.cpp src/app/listing.cpp)
target_link_libraries(molsph PRIVATE molsph_core molsph_warnings)

add_executable(molsph_benchmark experiments/benchmark/benchmark.cpp experiments/benchmark/cost_measures.cpp)
target_link_libraries(molsph_benchmark PRIVATE molsph_core molsph_warnings)

if(MOLSPH_FUZZ)
  add_executable(molsph_fuzz_config tests/fuzz/config_fuzz.cpp src/io/config_file.cpp src/io/input_file.cpp
    src/core/parameter_set.cpp)
  target_include_directories(molsph_fuzz_config PRIVATE ${CMAKE_SOURCE_DIR}/include)
  target_compile_options(molsph_fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(molsph_fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(molsph_fuzz_config PRIVATE fmt::fmt tomlplusplus::tomlplusplus molsph_warnings)
endif()

if(MOLSPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
