# compare: the registry of solid back-ends, the metrics library (on plain data and run
# files) and the fsiv command line.
add_library(fsiv_solids solid_factory.cpp)
target_include_directories(fsiv_solids PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/fsiv>)
target_link_libraries(fsiv_solids PUBLIC fsiv_common fsiv_sls fsiv_zfm)
add_library(fsiv_metrics damped_oscillation.cpp discretization_error.cpp exact_solutions.cpp gate_file.cpp ladder.cpp
  material_point.cpp metrics.cpp
  run_comparison.cpp study_quantity.cpp)
target_include_directories(fsiv_metrics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/fsiv>)
target_link_libraries(fsiv_metrics PUBLIC fsiv_common fsiv_solids PRIVATE fmt::fmt tomlplusplus::tomlplusplus)

find_package(Python3 REQUIRED COMPONENTS Interpreter)  # report.py: matplotlib, h5py
add_library(fsiv_cli cli.cpp cli_compare.cpp cli_converge.cpp cli_gate.cpp cli_run.cpp cli_sample.cpp process_pool.cpp
  cli_launcher.cpp convergence_study.cpp slurm_launcher.cpp study_runs.cpp study_tables.cpp)
include(GNUInstallDirs)
target_compile_definitions(fsiv_cli PRIVATE FSIV_PYTHON="${Python3_EXECUTABLE}"
                                            FSIV_REPORT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/report.py"
                                            FSIV_REPORT_INSTALL_DIR="${CMAKE_INSTALL_DATADIR}/fsiv")
target_include_directories(fsiv_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fsiv_cli PUBLIC fsiv_common fsiv_metrics fsiv_solids
  PRIVATE CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)

add_executable(fsiv main.cpp)
target_link_libraries(fsiv PRIVATE fsiv_cli)

# `cmake --install build --prefix PREFIX`: PREFIX/bin/fsiv, PREFIX/share/fsiv/report.py
# (which the installed fsiv finds beside it), and the shipped scenes, gates and
# reference data under PREFIX/share/fsiv/data.
install(TARGETS fsiv RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES report.py fsiv_results.py DESTINATION ${CMAKE_INSTALL_DATADIR}/fsiv)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fsiv/data)
