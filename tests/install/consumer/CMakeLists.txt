# A project outside undulate's tree that uses the installed package (tests/install/install_test.sh).
cmake_minimum_required(VERSION 3.25)
project(undulate_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(undulate 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE undulate::mechanics_io)
