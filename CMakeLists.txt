cmake_minimum_required(VERSION 3.22)
project(sphfsi VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPHFSI_NATIVE "Compile for the host CPU (-march=native)" OFF)
option(SPHFSI_WERROR "Treat warnings as errors" OFF)
option(SPHFSI_TESTS "Build the test suite" ON)
option(SPHFSI_SHARED "Build the installed shared libraries (sphfsi::sph, sphfsi::fsi)" ON)
option(SPHFSI_SANITIZE "Build every target with AddressSanitizer and UBSan (docs/testing.md)" OFF)
option(SPHFSI_FUZZ "Build the libFuzzer targets in fuzz/ only (clang; docs/testing.md)" OFF)

# The sanitizer build (build-asan/ in scripts/test.sh): every target of the
# project, compiled and linked with ASan (leak detection included) and UBSan,
# which aborts on its first report. -O2 replaces the build type's -O3 (the
# fluid library keeps its own -O3: the pair loops dominate the test time).
if(SPHFSI_SANITIZE)
  set(SPHFSI_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_compile_options(${SPHFSI_SANITIZER_FLAGS} -g -O2)
  add_link_options(${SPHFSI_SANITIZER_FLAGS})
  # The instrumentation makes g++'s -Wmaybe-uninitialized fire on
  # std::function and std::optional internals (GCC's manual: sanitizers
  # raise its false positives); the other builds keep the warning. g++'s
  # "undefined" leaves out float-cast-overflow (clang's has it): an infinite
  # double converted to an integer went unseen (2056618).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized -fsanitize=float-cast-overflow
      -fno-sanitize-recover=float-cast-overflow)
    add_link_options(-fsanitize=float-cast-overflow)
  endif()
endif()
# The fuzz build (build-fuzz/, scripts/fuzz.sh): clang's libFuzzer, whose
# coverage instrumentation goes into every target along with the sanitizers;
# only the fuzz targets and the libraries they link are built.
if(SPHFSI_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SPHFSI_FUZZ needs clang (CXX=clang++ CC=clang): libFuzzer is clang's")
  endif()
  if(SPHFSI_SANITIZE OR SPHFSI_TESTS OR SPHFSI_SHARED)
    message(FATAL_ERROR "SPHFSI_FUZZ builds the fuzz targets only: configure it with "
      "-DSPHFSI_TESTS=OFF -DSPHFSI_SHARED=OFF (and without SPHFSI_SANITIZE)")
  endif()
  set(SPHFSI_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_compile_options(-fsanitize=fuzzer-no-link ${SPHFSI_SANITIZER_FLAGS} -g -O1)
  add_link_options(${SPHFSI_SANITIZER_FLAGS})
endif()

include(GNUInstallDirs)
# Installed libraries and the command find PETSc, VTK and the rest where
# they were found at build time.
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)

# A shared library exporting only the symbols its version script names
# (and refusing to link with an unresolved symbol).
function(sphfsi_export_only target map)
  target_link_options(${target} PRIVATE "LINKER:--version-script=${map}" "LINKER:--no-undefined")
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${map})
endfunction()

# A shared library compiled as its static twin: -fPIC alone makes g++
# treat every global function as interposable, and so not inline it, which
# moved last bits (a solid's particle sites at t = 0 differed by an ulp
# between the command and the coupler API). Interposing is impossible here
# anyway: the version scripts export the API only.
function(sphfsi_same_code_as_static target)
  target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition>)
endfunction()

find_package(OpenMP REQUIRED COMPONENTS CXX)
if(SPHFSI_FUZZ)
  # clang 14 rejects libsph's OpenMP regions inside generic lambdas ("reference
  # to local variable declared in enclosing function"), and the fuzz targets
  # run no simulation: they compile without OpenMP and link its runtime for
  # the omp_* calls.
  set_property(TARGET OpenMP::OpenMP_CXX PROPERTY INTERFACE_COMPILE_OPTIONS "")
  add_compile_options(-Wno-source-uses-openmp)
endif()
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
# Eigen (libeigen3-dev) for the finite elements' small dense algebra.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# PETSc (Debian's libpetsc-real-dev, 3.18) ships a pkg-config file; its
# headers include mpi.h, so MPI comes along.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSc REQUIRED IMPORTED_TARGET PETSc)
# HDF5: the OpenMPI build PETSc uses (libhdf5-openmpi-dev), for load histories.
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-openmpi)
find_package(MPI REQUIRED COMPONENTS CXX)

# Warnings and the flags the pair loops need to vectorise: without
# -fno-math-errno g++ keeps a scalar sqrt call inside "vectorised" loops.
add_library(sphfsi_options INTERFACE)
target_compile_options(sphfsi_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -fno-math-errno
  $<$<BOOL:${SPHFSI_WERROR}>:-Werror>
  $<$<BOOL:${SPHFSI_NATIVE}>:-march=native>)

add_subdirectory(libsph)
add_subdirectory(libfsi)
add_subdirectory(apps)
if(SPHFSI_SHARED)
  include(cmake/Install.cmake)
endif()

if(SPHFSI_TESTS)
  enable_testing()
  add_subdirectory(tests)
  # What the unit and integration labels run, as one target: one make goal
  # builds it on every core (the sanitizer build in scripts/test.sh; several
  # goals are built one after the other).
  add_custom_target(unit_integration_tests)
  add_dependencies(unit_integration_tests sph_unit_tests fsi_unit_tests sph_integration_tests
    sphfsi)
  if(SPHFSI_SHARED)
    add_dependencies(unit_integration_tests participant_tests)
  endif()
endif()
if(SPHFSI_FUZZ)
  add_subdirectory(fuzz)
endif()
