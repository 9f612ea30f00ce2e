# libfsi: structures on PETSc and (next) the coupler. PETSc stays out of the
# public headers (include/fsi); its C++ layer is src/petsc.
add_library(fsi
  src/petsc/Petsc.cpp
  src/RigidBody.cpp
  src/RigidStructure.cpp
  src/BodyParticles.cpp
  src/Coupler.cpp
  src/io/LoadsH5.cpp
  src/solid/Element.cpp
  src/solid/SolidMesh.cpp
  src/solid/ElasticSolid.cpp
  src/ElasticStructure.cpp
  src/io/SolidFrames.cpp)
add_library(fsi::fsi ALIAS fsi)
target_include_directories(fsi PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(fsi PUBLIC sph::sph PRIVATE sphfsi_options PkgConfig::PETSc PkgConfig::HDF5 MPI::MPI_CXX Eigen3::Eigen
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
# GCC 12 reports a false "may be used uninitialized" inside its AVX-512
# intrinsics when it inlines Eigen's small fixed-size kernels (GCC bug
# 105593); the element code itself is warning-clean.
set_source_files_properties(src/solid/Element.cpp src/solid/ElasticSolid.cpp src/Coupler.cpp
  PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
