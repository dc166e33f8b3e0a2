# A program outside the tree that uses an installed tissueq (find_package).
cmake_minimum_required(VERSION 3.25)
project(tissueq_consumer LANGUAGES CXX)
find_package(tissueq 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE tissueq::control tissueq::learning tissueq::system)
