# A host application as a user would write it: find_package(Gloam), link Gloam::gloam.
cmake_minimum_required(VERSION 3.25)
project(GloamConsumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(Gloam 0.1 REQUIRED)
add_executable(gloam_consumer main.cpp)
target_link_libraries(gloam_consumer PRIVATE Gloam::gloam)
