# zfm: the Lagrangian finite-element baseline (issue 5). CGAL is found and linked here only.
find_package(CGAL REQUIRED)
add_library(fsiv_zfm force_spreading.cpp mesh_generation.cpp patch_recovery.cpp triangle_mesh.cpp volume_correction.cpp zfm_settings.cpp zfm_solid.cpp)
target_include_directories(fsiv_zfm PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/fsiv>)
target_link_libraries(fsiv_zfm PUBLIC fsiv_common PRIVATE CGAL::CGAL)
