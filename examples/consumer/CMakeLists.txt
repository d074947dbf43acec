# A project outside the loadcomp tree that uses the installed package:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<loadcomp install prefix>
cmake_minimum_required(VERSION 3.25)
project(loadcomp_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(loadcomp CONFIG REQUIRED COMPONENTS io)

add_executable(app main.cpp)
target_link_libraries(app PRIVATE loadcomp::loadcomp loadcomp::io)
target_compile_options(app PRIVATE -Wall -Wextra -Wpedantic -Werror)
