# A project outside seepfail that uses the installed package.
cmake_minimum_required(VERSION 3.16)
project(seepfail_consumer LANGUAGES C CXX)
find_package(seepfail 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE seepfail::coupling)
