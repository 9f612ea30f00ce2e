# libsph: the weakly compressible SPH fluid library.
add_library(sph_headers INTERFACE)
target_include_directories(sph_headers INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)

add_library(sph
  src/Params.cpp
  src/Geometry.cpp
  src/NeighborGrid.cpp
  src/Simulation.cpp
  src/BoundaryModel.cpp
  src/Ordering.cpp
  src/TimeStep.cpp
  src/Probes.cpp
  src/io/FrameWriter.cpp
  src/io/CsvWriter.cpp)
add_library(sph::sph ALIAS sph)
target_link_libraries(sph
  PUBLIC sph_headers OpenMP::OpenMP_CXX
  PRIVATE sphfsi_options fmt::fmt VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
target_compile_options(sph PRIVATE -O3)
# The neighbour-buffer fill copies many short runs: as memmove calls they
# cost more than the pair loop itself.
set_source_files_properties(src/Simulation.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-tree-loop-distribute-patterns")
