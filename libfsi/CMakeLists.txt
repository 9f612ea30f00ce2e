# libfsi: structures on PETSc and (next) the coupler. PETSc stays out of the
# public headers (include/fsi); its C++ layer is src/petsc.
set(FSI_SOURCES
  src/petsc/Petsc.cpp
  src/RigidBody.cpp
  src/RigidStructure.cpp
  src/BodyParticles.cpp
  src/Coupler.cpp
  src/CouplerState.cpp
  src/io/LoadsH5.cpp
  src/io/StateBag.cpp
  src/solid/Element.cpp
  src/mesh/SolidMesh.cpp
  src/solid/ElasticSolid.cpp
  src/solid/SolidResults.cpp
  src/solid/Alpha2State.cpp
  src/solid/NewtonFailure.cpp
  src/ElasticStructure.cpp
  src/io/SolidFrames.cpp
  src/mesh/SurfaceMesh.cpp
  src/external/ExternalStructure.cpp
  src/mesh/StructuralMesh.cpp
  src/loads/NodalLoads.cpp
  src/Validate.cpp
  src/case/CaseFile.cpp
  src/case/CaseStructures.cpp
  src/case/CaseSchema.cpp
  src/case/CaseSchemaStructures.cpp
  src/case/CaseSchemaDoc.cpp
  src/case/SolidSection.cpp
  src/case/TomlReader.cpp
  src/run/RunOutputs.cpp
  src/run/Driver.cpp
  src/run/RunChecks.cpp
  src/run/RunReport.cpp)
add_library(fsi STATIC ${FSI_SOURCES})
add_library(fsi::fsi ALIAS fsi)
target_include_directories(fsi PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(fsi PUBLIC sph::sph PRIVATE sphfsi_options fmt::fmt tomlplusplus::tomlplusplus PkgConfig::PETSc PkgConfig::HDF5 MPI::MPI_CXX Eigen3::Eigen
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
set_source_files_properties(src/run/Driver.cpp PROPERTIES
  COMPILE_DEFINITIONS SPHFSI_VERSION="${PROJECT_VERSION}")
# GCC 12 reports a false "may be used uninitialized" inside its AVX-512
# intrinsics when it inlines Eigen's small fixed-size kernels (GCC bug
# 105593); the element code itself is warning-clean.
set(FSI_PRIVATE_DEPS OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus PkgConfig::PETSc PkgConfig::HDF5 MPI::MPI_CXX Eigen3::Eigen
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
set_source_files_properties(src/solid/Element.cpp src/solid/ElasticSolid.cpp
  src/solid/SolidResults.cpp src/Coupler.cpp
  src/api/Participant.cpp
  PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)

# The installed coupler library (sphfsi::fsi): libfsi (the case reader
# included) and the API (fsi::Participant, the C API), exporting the API
# only.
if(SPHFSI_SHARED)
  add_library(sphfsi_fsi SHARED ${FSI_SOURCES} src/api/Participant.cpp src/api/fsi_c.cpp)
  set_target_properties(sphfsi_fsi PROPERTIES EXPORT_NAME fsi VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(sphfsi_fsi PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(sphfsi_fsi PUBLIC sphfsi_sph
    PRIVATE sphfsi_options fmt::fmt ${FSI_PRIVATE_DEPS})
  sphfsi_export_only(sphfsi_fsi ${PROJECT_SOURCE_DIR}/cmake/fsi.map)
  sphfsi_same_code_as_static(sphfsi_fsi)
endif()
