# ctest -L paraview: fsiv pair writes a small Couette pair, and compare/paraview_view.py
# --check opens its three .xmf files with ParaView's default reader, at every time step.
# Registered only where pvpython is found (tests/CMakeLists.txt skips it otherwise).
# Arguments: -DFSIV -DSOURCE_DIR -DWORK_DIR -DPVPYTHON
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${FSIV} pair ${SOURCE_DIR}/data/scenes/couette_elastic_layer.toml --set time.end=1
                        --set output.interval=0.25 --out ${WORK_DIR} --no-report
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fsiv pair failed (${rc})")
endif()
file(GLOB meshes ${WORK_DIR}/zfm_*.xmf)
execute_process(COMMAND ${PVPYTHON} ${SOURCE_DIR}/compare/paraview_view.py --check ${WORK_DIR}/sls.xmf
                        ${WORK_DIR}/zfm.xmf ${meshes}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(NOT rc EQUAL 0 OR NOT meshes)
  message(FATAL_ERROR "paraview_view.py --check failed (${rc}; meshes: ${meshes})\n${err}")
endif()
