# A project outside imubench that uses its installed CMake package (the package_consumer test).
cmake_minimum_required(VERSION 3.25)
project(imubench_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(imubench 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE imubench::algorithms)
