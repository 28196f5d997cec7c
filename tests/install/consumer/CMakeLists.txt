# A program outside the project, built against an installed libc3d.
cmake_minimum_required(VERSION 3.16)
project(c3d_consumer LANGUAGES C)
find_package(libc3d 1.0 REQUIRED)
add_executable(consumer_shared main.c)
target_link_libraries(consumer_shared PRIVATE libc3d::c3d)
add_executable(consumer_static main.c)
target_link_libraries(consumer_static PRIVATE libc3d::c3d_static)
