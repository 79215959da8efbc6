# A program embedding cellwatch, built against the installed package (out of the source tree):
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=<prefix> && cmake --build consumer-build
cmake_minimum_required(VERSION 3.25)
project(cellwatch_consumer LANGUAGES CXX)

find_package(cellwatch 0.1 REQUIRED)

add_executable(cellwatch_consumer main.cpp)
target_compile_features(cellwatch_consumer PRIVATE cxx_std_20)
target_link_libraries(cellwatch_consumer PRIVATE cellwatch::engine)
