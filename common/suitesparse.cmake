# SuiteSparse::SuiteSparse, an imported target for CHOLMOD and its orderings. Included by
# the build and by the installed fsivConfig.cmake.
# - SuiteSparse 7 and later install a CMake config per library (CHOLMODConfig.cmake,
#   target SuiteSparse::CHOLMOD, which brings AMD, COLAMD, CAMD, CCOLAMD and
#   SuiteSparse_config with it): used when found.
# - SuiteSparse 5.12 (Debian 12) ships no CMake config and no .pc file: the headers and
#   libraries are found one by one.
if(NOT TARGET SuiteSparse::SuiteSparse)
  find_package(CHOLMOD CONFIG QUIET)
  add_library(SuiteSparse::SuiteSparse INTERFACE IMPORTED)
  if(TARGET SuiteSparse::CHOLMOD)
    target_link_libraries(SuiteSparse::SuiteSparse INTERFACE SuiteSparse::CHOLMOD)
  elseif(TARGET SuiteSparse::CHOLMOD_static)
    target_link_libraries(SuiteSparse::SuiteSparse INTERFACE SuiteSparse::CHOLMOD_static)
  else()
    find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
    target_include_directories(SuiteSparse::SuiteSparse INTERFACE ${SUITESPARSE_INCLUDE_DIR})
    foreach(lib cholmod amd colamd camd ccolamd suitesparseconfig)
      find_library(SUITESPARSE_${lib}_LIBRARY NAMES ${lib} REQUIRED)
      target_link_libraries(SuiteSparse::SuiteSparse INTERFACE ${SUITESPARSE_${lib}_LIBRARY})
    endforeach()
  endif()
endif()
