add_executable(sphfsi main.cpp Run.cpp Bench.cpp ExportLoads.cpp)
target_link_libraries(sphfsi PRIVATE sphfsi_options sph::sph fsi::fsi CLI11::CLI11 fmt::fmt)
target_compile_definitions(sphfsi PRIVATE SPHFSI_VERSION="${PROJECT_VERSION}")

# Prints docs/case-files.md from the case schema (libfsi/src/case/CaseSchema.cpp).
add_executable(sphfsi-case-doc CaseDoc.cpp)
target_link_libraries(sphfsi-case-doc PRIVATE sphfsi_options fsi::fsi sph::sph)
