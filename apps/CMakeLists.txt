# The case-file reader is a library of its own so that the tests can use it.
add_library(sphfsi_case STATIC CaseFile.cpp CaseSchema.cpp CaseSchemaDoc.cpp SolidSection.cpp
  TomlReader.cpp)
target_include_directories(sphfsi_case PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sphfsi_case
  PUBLIC sph_headers fsi::fsi
  PRIVATE sphfsi_options tomlplusplus::tomlplusplus fmt::fmt)

add_executable(sphfsi main.cpp Run.cpp ExportLoads.cpp)
target_link_libraries(sphfsi PRIVATE sphfsi_options sphfsi_case sph::sph fsi::fsi CLI11::CLI11 fmt::fmt)
target_compile_definitions(sphfsi PRIVATE SPHFSI_VERSION="${PROJECT_VERSION}")

# Prints docs/case-files.md from the case schema (CaseSchema.cpp).
add_executable(sphfsi-case-doc CaseDoc.cpp)
target_link_libraries(sphfsi-case-doc PRIVATE sphfsi_options sphfsi_case sph::sph)

# The installed coupler library carries the case reader (a participant is
# created from a case file).
if(SPHFSI_SHARED)
  target_sources(sphfsi_fsi PRIVATE CaseFile.cpp CaseSchema.cpp CaseSchemaDoc.cpp SolidSection.cpp
    TomlReader.cpp)
  target_include_directories(sphfsi_fsi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(sphfsi_fsi PRIVATE tomlplusplus::tomlplusplus)
endif()
