# libFuzzer targets (SPHFSI_FUZZ=ON, clang; scripts/fuzz.sh builds and runs
# them): the case-file reader and the mesh readers. The libraries they link
# are built with coverage instrumentation and the sanitizers (top level).
foreach(name fuzz_case fuzz_mesh)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE sphfsi_options)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE SPHFSI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
target_link_libraries(fuzz_case PRIVATE sph::sph fsi::fsi)
target_link_libraries(fuzz_mesh PRIVATE fsi::fsi)
