# libsph: the weakly compressible SPH fluid library.
add_library(sph_headers INTERFACE)
target_include_directories(sph_headers INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)

set(SPH_SOURCES
  src/Params.cpp
  src/Geometry.cpp
  src/NeighborGrid.cpp
  src/Simulation.cpp
  src/BoundaryModel.cpp
  src/Ordering.cpp
  src/TimeStep.cpp
  src/Probes.cpp
  src/io/FrameWriter.cpp
  src/io/CsvWriter.cpp
  src/io/WriteGuard.cpp)
# The static library the command and the tests link; the installed shared
# one (sphfsi::sph, below) is built from the same sources.
add_library(sph STATIC ${SPH_SOURCES})
add_library(sph::sph ALIAS sph)
target_link_libraries(sph
  PUBLIC sph_headers OpenMP::OpenMP_CXX
  PRIVATE sphfsi_options fmt::fmt VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
target_compile_options(sph PRIVATE -O3)
# The neighbour-buffer fill copies many short runs: as memmove calls they
# cost more than the pair loop itself. (g++'s option; clang builds the fuzz
# targets only.)
set_source_files_properties(src/Simulation.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-fno-tree-loop-distribute-patterns>")

if(SPHFSI_SHARED)
  add_library(sphfsi_sph SHARED ${SPH_SOURCES})
  set_target_properties(sphfsi_sph PROPERTIES EXPORT_NAME sph VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(sphfsi_sph PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(sphfsi_sph PUBLIC cxx_std_20)
  target_link_libraries(sphfsi_sph PRIVATE sphfsi_options OpenMP::OpenMP_CXX fmt::fmt
    VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
  target_compile_options(sphfsi_sph PRIVATE -O3)
  sphfsi_export_only(sphfsi_sph ${PROJECT_SOURCE_DIR}/cmake/sph.map)
endif()
