# libsph: the weakly compressible SPH fluid library.
add_library(sph_headers INTERFACE)
target_include_directories(sph_headers INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)

set(SPH_SOURCES
  src/Params.cpp
  src/Geometry.cpp
  src/NeighborGrid.cpp
  src/Simulation.cpp
  src/SimulationState.cpp
  src/PairPassesDispatch.cpp
  src/BoundaryModel.cpp
  src/Ordering.cpp
  src/TimeStep.cpp
  src/Probes.cpp
  src/io/FrameWriter.cpp
  src/io/CsvWriter.cpp
  src/io/WriteGuard.cpp)
# The static library the command and the tests link; the installed shared
# one (sphfsi::sph, below) is built from the same sources.
# The pair passes (src/PairPasses.cpp: nearly all of a step's arithmetic)
# are compiled once per instruction set, and src/PairPassesDispatch.cpp
# picks at run time the widest the CPU runs, so that a portable build runs
# them as fast as a -march=native one (docs/performance.md). A native
# build, or one for another architecture, compiles the one variant `build`.
if(SPHFSI_NATIVE OR NOT CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(SPH_PASS_VARIANTS build)
  set(SPH_PASSES_MULTI 0)
  set(SPH_PASSES_ONE_NAME generic)
  if(SPHFSI_NATIVE)
    set(SPH_PASSES_ONE_NAME native)
  endif()
else()
  set(SPH_PASS_VARIANTS avx512 avx2 sse2)
  set(SPH_PASSES_MULTI 1)
  set(SPH_PASSES_ONE_NAME none)
endif()
set(SPH_PASS_FLAGS_avx512 -march=x86-64-v4)
set(SPH_PASS_FLAGS_avx2 -march=x86-64-v3)
set_source_files_properties(src/PairPassesDispatch.cpp PROPERTIES COMPILE_DEFINITIONS
  "SPH_PASSES_MULTI=${SPH_PASSES_MULTI};SPH_PASSES_ONE_NAME=\"${SPH_PASSES_ONE_NAME}\"")
# Adds the variants' objects to a library target. The neighbour-buffer
# fill copies many short runs: as memmove calls they cost more than the
# pair loop itself, hence -fno-tree-loop-distribute-patterns (g++'s option;
# clang builds the fuzz targets only).
function(sph_add_pair_passes target)
  get_target_property(type ${target} TYPE)
  foreach(isa ${SPH_PASS_VARIANTS})
    set(obj ${target}_passes_${isa})
    add_library(${obj} OBJECT src/PairPasses.cpp)
    target_link_libraries(${obj} PRIVATE sph_headers sphfsi_options OpenMP::OpenMP_CXX)
    target_compile_definitions(${obj} PRIVATE SPH_PASSES_ISA=${isa})
    target_compile_options(${obj} PRIVATE -O3 ${SPH_PASS_FLAGS_${isa}} -fno-trapping-math
      $<$<CXX_COMPILER_ID:GNU>:-fno-tree-loop-distribute-patterns>)
    if(type STREQUAL "SHARED_LIBRARY")
      set_target_properties(${obj} PROPERTIES POSITION_INDEPENDENT_CODE ON)
      sphfsi_same_code_as_static(${obj})
    endif()
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:${obj}>)
  endforeach()
endfunction()

add_library(sph STATIC ${SPH_SOURCES})
add_library(sph::sph ALIAS sph)
target_link_libraries(sph
  PUBLIC sph_headers OpenMP::OpenMP_CXX
  PRIVATE sphfsi_options fmt::fmt VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
target_compile_options(sph PRIVATE -O3)
sph_add_pair_passes(sph)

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
  sph_add_pair_passes(sphfsi_sph)
  sphfsi_export_only(sphfsi_sph ${PROJECT_SOURCE_DIR}/cmake/sph.map)
  sphfsi_same_code_as_static(sphfsi_sph)
endif()
