# A tiny downstream project: finds the installed cpose package and links cpose::cpose.
cmake_minimum_required(VERSION 3.16)
project(cpose_consumer C)
find_package(cpose 0.1 CONFIG REQUIRED)
add_executable(consumer main.c)
target_link_libraries(consumer PRIVATE cpose::cpose)
add_executable(quickstart quickstart.c)
target_link_libraries(quickstart PRIVATE cpose::cpose)
