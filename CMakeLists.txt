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
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
include(CTest)  # BUILD_TESTING (ON by default): the tests and their Catch2
if(BUILD_TESTING)
  # Catch2 v3 where it is packaged (Debian 13, Ubuntu 24.04), else v2.13 (Debian 12);
  # tests/catch.hpp hides the difference.
  find_package(Catch2 3 QUIET)
  if(NOT Catch2_FOUND)
    find_package(Catch2 2.13 REQUIRED)
  endif()
endif()

include(${PROJECT_SOURCE_DIR}/common/suitesparse.cmake)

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

include(GNUInstallDirs)
add_subdirectory(common)
add_subdirectory(sls)
add_subdirectory(zfm)
add_subdirectory(compare)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# The CMake package for downstream code: find_package(fsiv) gives fsiv::common (the fluid
# solver, scenes, run files), fsiv::sls, fsiv::zfm (the two back-ends), fsiv::solids (their
# registry: scene reading with both, make_solid) and fsiv::metrics (the comparison
# metrics), with their headers under include/fsiv.
set_target_properties(fsiv_common PROPERTIES EXPORT_NAME common)
set_target_properties(fsiv_sls PROPERTIES EXPORT_NAME sls)
set_target_properties(fsiv_zfm PROPERTIES EXPORT_NAME zfm)
set_target_properties(fsiv_solids PROPERTIES EXPORT_NAME solids)
set_target_properties(fsiv_metrics PROPERTIES EXPORT_NAME metrics)
install(TARGETS fsiv_common fsiv_sls fsiv_zfm fsiv_solids fsiv_metrics EXPORT fsivTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(dir common sls zfm)
  file(GLOB headers ${PROJECT_SOURCE_DIR}/${dir}/*.hpp)
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fsiv)
endforeach()
install(FILES compare/solid_factory.hpp compare/metrics.hpp compare/gate_file.hpp compare/ladder.hpp compare/run_comparison.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fsiv)
set(FSIV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/fsiv)
install(EXPORT fsivTargets NAMESPACE fsiv:: DESTINATION ${FSIV_CMAKE_DIR})
include(CMakePackageConfigHelpers)
# The config finds what the static libraries link (CGAL for ZFM's meshing, and the
# private fmt, toml++ and FFTW too) and the SuiteSparse target (common/suitesparse.cmake).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fsivConfig.cmake.in [=[
@PACKAGE_INIT@
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.4 NO_MODULE)
find_dependency(HDF5 COMPONENTS C)
find_dependency(tomlplusplus 3)
find_dependency(fmt)
find_dependency(muparser)
find_dependency(OpenMP COMPONENTS CXX)
find_dependency(CGAL)
find_dependency(PkgConfig)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
include(${CMAKE_CURRENT_LIST_DIR}/suitesparse.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/fsivTargets.cmake)
check_required_components(fsiv)
]=])
configure_package_config_file(${CMAKE_CURRENT_BINARY_DIR}/fsivConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/fsivConfig.cmake
                              INSTALL_DESTINATION ${FSIV_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fsivConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fsivConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/fsivConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/common/suitesparse.cmake DESTINATION ${FSIV_CMAKE_DIR})
