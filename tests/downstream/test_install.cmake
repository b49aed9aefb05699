# ctest -R install: installs this build into a scratch prefix, builds the downstream
# project against it with find_package(fsiv), and checks that it steps the Couette scene
# to the kinetic energy `fsiv run` prints, with each back-end; then that the installed fsiv
# pair writes its report.
# Arguments: -DBUILD_DIR -DSOURCE_DIR -DWORK_DIR -DFSIV
set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/downstream -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
set(scene ${SOURCE_DIR}/data/scenes/couette_elastic_layer.toml)
foreach(backend sls zfm)
  run(${WORK_DIR}/build/run_steps ${scene} ${backend} 20)
  string(REGEX MATCH "kinetic energy ([^\n]+)" _ "${out}")
  set(downstream ${CMAKE_MATCH_1})
  run(${FSIV} run ${scene} --solid ${backend} --set time.max_steps=20 --out ${WORK_DIR}/${backend}.h5)
  string(REGEX MATCH "kinetic energy ([^\n]+)" _ "${out}")
  if(NOT downstream OR NOT downstream STREQUAL CMAKE_MATCH_1)
    message(FATAL_ERROR "${backend}: the downstream build reads kinetic energy '${downstream}', fsiv run '${CMAKE_MATCH_1}'")
  endif()
  message(STATUS "${backend}: kinetic energy ${downstream} from both")
endforeach()
# The installed fsiv draws its report with the installed report.py and fsiv_results.py.
run(${prefix}/bin/fsiv pair ${scene} --set time.max_steps=20 --out ${WORK_DIR}/pair)
if(NOT EXISTS ${WORK_DIR}/pair/report.html OR NOT EXISTS ${WORK_DIR}/pair/series.png)
  message(FATAL_ERROR "the installed fsiv pair wrote no report in ${WORK_DIR}/pair")
endif()
message(STATUS "the installed fsiv pair wrote its report")
