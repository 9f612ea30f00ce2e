# libfsi: structures on PETSc and (next) the coupler. PETSc stays out of the
# public headers (include/fsi); its C++ layer is src/petsc.
add_library(fsi
  src/petsc/Petsc.cpp
  src/RigidBody.cpp
  src/RigidStructure.cpp
  src/BodyParticles.cpp
  src/Coupler.cpp
  src/io/LoadsH5.cpp)
add_library(fsi::fsi ALIAS fsi)
target_include_directories(fsi PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(fsi PUBLIC sph::sph PRIVATE sphfsi_options PkgConfig::PETSc PkgConfig::HDF5 MPI::MPI_CXX)
