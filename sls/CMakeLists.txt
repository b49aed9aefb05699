# sls: the solid level set back-end (issue 4).
add_library(fsiv_sls sls_settings.cpp sls_solid.cpp)
target_include_directories(fsiv_sls PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/fsiv>)
target_link_libraries(fsiv_sls PUBLIC fsiv_common)
