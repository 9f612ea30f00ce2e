// libFuzzer target: the case-file reader, fsi::parseFullCase, on
// any text. A CaseError (or an sph::Error / fsi::Error from a library it
// calls) is the reader's answer to bad input; anything else escaping, a
// crash, a sanitizer report, a leak or a hang is a finding. The source is a
// file in tests/data/, so that relative mesh paths (mesh = "plate2d.inp")
// resolve to the test meshes there.
#include <cstddef>
#include <cstdint>
#include <fsi/Case.hpp>
#include <fsi/Error.hpp>
#include <sph/Error.hpp>
#include <string>
#include <string_view>

namespace {
const std::string kSource = SPHFSI_SOURCE_DIR "/tests/data/fuzz_case.toml";
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // PETSc (and MPI) start once here rather than inside the first input
  // that reads a Gmsh mesh, so that their start-up is no input's allocation.
  fsi::initialize(nullptr, nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)fsi::parseFullCase(text, kSource);
  } catch (const fsi::CaseError&) {
  } catch (const sph::Error&) {
  } catch (const fsi::Error&) {
  }
  return 0;
}
