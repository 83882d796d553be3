# A tiny project that uses an installed heliguard through find_package (see install_consumer.cmake).
cmake_minimum_required(VERSION 3.20)
project(heliguard_consumer LANGUAGES CXX)
find_package(heliguard 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE heliguard::campaign heliguard::traffic)
