# A program built on an installed softpath (docs/library.md):
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-consumer
cmake_minimum_required(VERSION 3.20)
project(softpath_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(softpath REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE softpath::softpath)
