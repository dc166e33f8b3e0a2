# A robot program of one's own, built against an installed tissueq:
#   cmake -S examples/echo_arm -B build-echo -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
project(echo_arm LANGUAGES CXX)
find_package(tissueq 0.1 REQUIRED)
add_executable(echo_arm main.cpp)
target_compile_features(echo_arm PRIVATE cxx_std_20)
target_link_libraries(echo_arm PRIVATE tissueq::system)
