# Built by install_test.cmake against an INSTALLED visionpipe (not part of the main build): proves
# that find_package(visionpipe) gives a usable visionpipe::core, and loads and runs the example
# plugin built out of tree.
cmake_minimum_required(VERSION 3.25)
project(visionpipe_installed_consumer LANGUAGES CXX)

find_package(visionpipe REQUIRED)
find_package(GTest REQUIRED)

add_executable(load_example_test load_example_test.cpp)
target_link_libraries(load_example_test PRIVATE visionpipe::core GTest::gtest_main)
