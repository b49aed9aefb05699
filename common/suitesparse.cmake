# SuiteSparse::SuiteSparse, an imported target for CHOLMOD and its orderings: SuiteSparse
# 5.12 (Debian 12) ships no CMake config and no .pc file. Included by the build and by the
# installed fsivConfig.cmake.
if(NOT TARGET SuiteSparse::SuiteSparse)
  find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
  add_library(SuiteSparse::SuiteSparse INTERFACE IMPORTED)
  target_include_directories(SuiteSparse::SuiteSparse INTERFACE ${SUITESPARSE_INCLUDE_DIR})
  foreach(lib cholmod amd colamd camd ccolamd suitesparseconfig)
    find_library(SUITESPARSE_${lib}_LIBRARY NAMES ${lib} REQUIRED)
    target_link_libraries(SuiteSparse::SuiteSparse INTERFACE ${SUITESPARSE_${lib}_LIBRARY})
  endforeach()
endif()
