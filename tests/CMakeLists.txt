# Tests: Catch2 (v3, or v2.13; catch.hpp) registered with CTest. Labels: "long" marks
# studies that run on demand (ctest -L long); CI runs everything else (ctest -LE long).
include(Catch)
if(Catch2_VERSION VERSION_GREATER_EQUAL 3)
  add_library(catch_main INTERFACE)
  target_link_libraries(catch_main INTERFACE Catch2::Catch2WithMain)
  set(FSIV_CATCH2_DEFINITION FSIV_CATCH2_V3)
else()
  add_library(catch_main OBJECT catch_main.cpp)
  target_link_libraries(catch_main PUBLIC Catch2::Catch2)
  set(FSIV_CATCH2_DEFINITION "")
endif()

add_library(fsiv_test_support STATIC test_support.cpp)
target_link_libraries(fsiv_test_support PUBLIC fsiv_cli Catch2::Catch2 catch_main)
target_compile_definitions(fsiv_test_support PUBLIC FSIV_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ${FSIV_CATCH2_DEFINITION}
                                                   PRIVATE FSIV_CLI="$<TARGET_FILE:fsiv>")
add_dependencies(fsiv_test_support fsiv)

# Catch cases tagged [long] become CTest tests labelled "long"; the others get the
# labels given here. Only a file declared WITH_LONG is searched for [long] cases: a
# search that finds none makes CatchAddTests print "contains no tests!".
function(fsiv_test name)
  cmake_parse_arguments(PARSE_ARGV 1 FSIV_TEST "WITH_LONG" "" "")
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE fsiv_test_support)
  catch_discover_tests(${name} TEST_SPEC "~[long]" TEST_PREFIX "${name}: "
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES LABELS "${FSIV_TEST_UNPARSED_ARGUMENTS}")
  if(FSIV_TEST_WITH_LONG)
    catch_discover_tests(${name} TEST_SPEC "[long]" TEST_PREFIX "${name}: "
                         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES LABELS "long")
  endif()
endfunction()

fsiv_test(test_operators unit)
fsiv_test(test_scene unit)
fsiv_test(test_output unit)
fsiv_test(test_convergence convergence)
fsiv_test(test_cavity convergence)
fsiv_test(test_hydrostatic unit)
fsiv_test(test_level_set level_set)
fsiv_test(test_surface_tension surface_tension)
fsiv_test(test_capillary_oscillation surface_tension)
fsiv_test(test_sls sls WITH_LONG)
fsiv_test(test_zfm zfm WITH_LONG)
fsiv_test(test_force_spreading zfm)
fsiv_test(test_metrics unit)
fsiv_test(test_discretization_error unit)
fsiv_test(test_energy energy)
fsiv_test(test_stability stability WITH_LONG)
fsiv_test(test_steady_shear coupling)
fsiv_test(test_threads unit)
fsiv_test(test_bad_input unit)
fsiv_test(test_compare compare WITH_LONG)
fsiv_test(test_manufactured_disk compare)
fsiv_test(test_stop unit)
fsiv_test(test_faults unit)
fsiv_test(test_fuzz unit)
fsiv_test(test_restart unit)
target_compile_definitions(test_fuzz PRIVATE FSIV_CLI="$<TARGET_FILE:fsiv>")
add_dependencies(test_fuzz fsiv)
target_compile_definitions(test_stop PRIVATE FSIV_CLI="$<TARGET_FILE:fsiv>")
add_dependencies(test_stop fsiv)
target_compile_definitions(test_faults PRIVATE FSIV_CLI="$<TARGET_FILE:fsiv>")
add_dependencies(test_faults fsiv)
target_compile_definitions(test_compare PRIVATE FSIV_CLI="$<TARGET_FILE:fsiv>")
target_link_libraries(test_compare PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_compare fsiv)
target_compile_definitions(test_manufactured_disk PRIVATE FSIV_CLI="$<TARGET_FILE:fsiv>")
target_link_libraries(test_manufactured_disk PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_manufactured_disk fsiv)

if(FSIV_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_fluid_step bench_fluid_step.cpp)
  target_link_libraries(bench_fluid_step PRIVATE fsiv_cli benchmark::benchmark)
  target_compile_definitions(bench_fluid_step PRIVATE FSIV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_executable(bench_solid_step bench_solid_step.cpp)
  target_link_libraries(bench_solid_step PRIVATE fsiv_cli benchmark::benchmark)
  target_compile_definitions(bench_solid_step PRIVATE FSIV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_executable(bench_level_set bench_level_set.cpp)
  target_link_libraries(bench_level_set PRIVATE fsiv_common benchmark::benchmark)
endif()

# The installed CMake package, used by a downstream project (tests/downstream).
add_test(NAME "install: find_package(fsiv) builds a downstream project that steps a scene as fsiv run does"
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/scratch_install -DFSIV=$<TARGET_FILE:fsiv>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/test_install.cmake)
set_tests_properties("install: find_package(fsiv) builds a downstream project that steps a scene as fsiv run does"
                     PROPERTIES LABELS install)

# --launcher slurm against a real Slurm (.ci/slurm-up starts a one-node one): skipped
# (exit 77) when sinfo finds no idle node.
add_executable(test_slurm test_slurm.cpp)
target_link_libraries(test_slurm PRIVATE fsiv_test_support)
target_compile_definitions(test_slurm PRIVATE FSIV_CLI="$<TARGET_FILE:fsiv>")
set(slurm_test "slurm: the Couette ladder's orders through sbatch equal the local ones, and a cancelled task fails its run")
add_test(NAME ${slurm_test}
         COMMAND sh -c "timeout 5 sinfo -h -o %T 2>/dev/null | grep -qx idle || { echo 'no idle Slurm node (.ci/slurm-up starts one): skipped'; exit 77; }; exec '$<TARGET_FILE:test_slurm>'"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(${slurm_test} PROPERTIES LABELS slurm SKIP_RETURN_CODE 77)

# compare/fsiv_results.py, the Python reader that report.py uses, against fsiv's own output.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME "fsiv_results.py: series and snapshots as fsiv run and fsiv sample report them"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_fsiv_results.py $<TARGET_FILE:fsiv>
                 ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/scratch_fsiv_results)
set_tests_properties("fsiv_results.py: series and snapshots as fsiv run and fsiv sample report them"
                     PROPERTIES LABELS compare)

# The disk-twist manufactured solution: its forcing re-derived with sympy from the reference
# map as SLS computes the stress, and the scene's expressions checked against it.
add_test(NAME "mms: disk_twist's forcing is rho Du/Dt - mu lap u - div sigma of its exact motion, as its scene writes it"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mms/disk_twist.py --check
                 ${CMAKE_SOURCE_DIR}/data/scenes/disk_twist.toml)
set_tests_properties("mms: disk_twist's forcing is rho Du/Dt - mu lap u - div sigma of its exact motion, as its scene writes it"
                     PROPERTIES LABELS unit)

# The XDMF files in ParaView (skipped without pvpython; .ci/setup does not install it).
find_program(PVPYTHON pvpython)
set(paraview_test "paraview: every field of an SLS and a ZFM run loads, and solid_phi_s contours at 0")
if(PVPYTHON)
  add_test(NAME ${paraview_test}
           COMMAND ${CMAKE_COMMAND} -DFSIV=$<TARGET_FILE:fsiv> -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/scratch_paraview -DPVPYTHON=${PVPYTHON}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/test_paraview.cmake)
else()
  add_test(NAME ${paraview_test}
           COMMAND sh -c "echo 'pvpython not found (Debian: python3-paraview): the ParaView check is skipped'; exit 77")
endif()
set_tests_properties(${paraview_test} PROPERTIES LABELS paraview SKIP_RETURN_CODE 77)

# The report page in headless Chromium (compare/report_in_browser.py: exit 77, a skip,
# without a browser; .ci/setup does not install one).
set(browser_test "browser: the report's images load and it does not scroll sideways at 1400 and 900 px")
set(browser_dir ${CMAKE_CURRENT_BINARY_DIR}/scratch_browser)
add_test(NAME ${browser_test}
         COMMAND sh -c "rm -rf '${browser_dir}' && '$<TARGET_FILE:fsiv>' pair '${CMAKE_SOURCE_DIR}/data/scenes/cavity_elastic_wall.toml' \
                        --set grid.nx=24 --set grid.ny=24 --set time.end=4 --out '${browser_dir}' --quiet && \
                        '${Python3_EXECUTABLE}' '${CMAKE_SOURCE_DIR}/compare/report_in_browser.py' '${browser_dir}/report.html' \
                        --png '${browser_dir}/report.png'")
set_tests_properties(${browser_test} PROPERTIES LABELS browser SKIP_RETURN_CODE 77)
