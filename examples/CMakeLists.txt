# The examples of external structural codes, built against an installed
# sphfsi (cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=PREFIX):
# the three lines a user's project needs are the find_package and the
# target_link_libraries of each program.
cmake_minimum_required(VERSION 3.22)
project(sphfsi_examples LANGUAGES C CXX Fortran)

find_package(sphfsi 0.1 CONFIG REQUIRED)

add_executable(spring_plate_cpp spring_plate_cpp.cpp)
target_link_libraries(spring_plate_cpp PRIVATE sphfsi::fsi)

add_executable(spring_plate_c spring_plate_c.c)
target_link_libraries(spring_plate_c PRIVATE sphfsi::fsi m)

# The Fortran module is compiled with the program (its .mod files are
# specific to the compiler and its version).
add_executable(spring_plate_fortran spring_plate_fortran.f90 ${sphfsi_FORTRAN_MODULE_SOURCE})
target_link_libraries(spring_plate_fortran PRIVATE sphfsi::fsi)
