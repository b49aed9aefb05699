# fsiv: a fluid-structure interaction verification framework.
# One library per folder; dependencies point one way: common <- sls, zfm <- compare.
cmake_minimum_required(VERSION 3.22)
project(fsiv VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FSIV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FSIV_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)

add_compile_options(-Wall -Wextra)
if(FSIV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # GCC 12 reports false maybe-uninitialized warnings inside libstdc++ <regex> under ASan.
  add_compile_options(-Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- dependencies (see README "Dependencies" for what each is for) ---------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(muparser REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3 REQUIRED)
include(CTest)  # BUILD_TESTING (ON by default): the tests and their Catch2
if(BUILD_TESTING)
  # Catch2 v3 where it is packaged (Debian 13, Ubuntu 24.04), else v2.13 (Debian 12);
  # tests/catch.hpp hides the difference.
  find_package(Catch2 3 QUIET)
  if(NOT Catch2_FOUND)
    find_package(Catch2 2.13 REQUIRED)
  endif()
endif()

# SuiteSparse 5.12 ships no CMake config and no .pc file.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
add_library(SuiteSparse::SuiteSparse INTERFACE IMPORTED)
target_include_directories(SuiteSparse::SuiteSparse INTERFACE ${SUITESPARSE_INCLUDE_DIR})
foreach(lib cholmod amd colamd camd ccolamd suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY NAMES ${lib} REQUIRED)
  target_link_libraries(SuiteSparse::SuiteSparse INTERFACE ${SUITESPARSE_${lib}_LIBRARY})
endforeach()

# Build version recorded in every output file.
find_package(Git QUIET)
set(FSIV_GIT_VERSION "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE FSIV_GIT_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET)
endif()
set(FSIV_VERSION_STRING "${PROJECT_VERSION}+${FSIV_GIT_VERSION}")

add_subdirectory(common)
add_subdirectory(sls)
add_subdirectory(zfm)
add_subdirectory(compare)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
