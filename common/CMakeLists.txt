# common: the shared fluid solver and what both solid back-ends need.
add_library(fsiv_common
  advection.cpp body_force.cpp boundary.cpp expression.cpp fluid_model.cpp grid.cpp
  contour.cpp divergence_free_band.cpp hdf5_file.cpp level_set.cpp line_sample.cpp operators.cpp parallel.cpp reference_profile.cpp
  run_driver.cpp shape.cpp stop_request.cpp write_error.cpp xdmf_writer.cpp
  run_file.cpp run_writer.cpp scene.cpp separable_solver.cpp simulation.cpp solid_coupling.cpp solid_model.cpp spd_solver.cpp viscous_solve.cpp weighted_gram.cpp)
target_include_directories(fsiv_common PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/fsiv>)
target_link_libraries(fsiv_common
  PUBLIC Eigen3::Eigen SuiteSparse::SuiteSparse HDF5::HDF5 muparser::muparser OpenMP::OpenMP_CXX
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt PkgConfig::FFTW3)
target_compile_definitions(fsiv_common PRIVATE FSIV_VERSION="${FSIV_VERSION_STRING}")
# Code built on a sanitized install must be sanitized too: Eigen allocates differently
# under AddressSanitizer, so an Eigen object made in one and freed in the other breaks.
if(FSIV_SANITIZE)
  target_compile_options(fsiv_common INTERFACE -fsanitize=address,undefined)
  target_link_options(fsiv_common INTERFACE -fsanitize=address,undefined)
endif()
