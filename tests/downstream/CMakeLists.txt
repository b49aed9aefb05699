# A downstream project of the installed fsiv package: find_package(fsiv), one executable
# that runs a scene with either back-end through the libraries alone (test_install.cmake
# builds it against an install of this tree and checks it against fsiv run).
cmake_minimum_required(VERSION 3.22)
project(fsiv_downstream LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(fsiv 0.1 REQUIRED)
add_executable(run_steps run_steps.cpp)
target_link_libraries(run_steps PRIVATE fsiv::solids)
