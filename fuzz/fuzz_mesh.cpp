// libFuzzer target: the mesh readers on any text. A Gmsh-looking input
// (one with "$MeshFormat") goes to the structural reader as a .msh and to
// the elastic solid's reader (readGmshMesh, through PETSc's DMPlex, which
// reads a file: the input is written to an in-memory memfd file), anything
// else to the structural reader as a CalculiX .inp; the structural reader
// runs in 2D and in 3D. An fsi::Error is the readers' answer to bad input;
// anything else escaping, a crash, a sanitizer report, a leak, a hang or a
// mesh that indexes past its nodes is a finding.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fsi/Error.hpp>
#include <fsi/SolidMesh.hpp>
#include <fsi/StructuralMesh.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

/// Aborts (a finding) unless every index of the mesh names one of its nodes.
void checkIndices(const std::vector<std::size_t>& connectivity, std::size_t per,
                  std::size_t nodes) {
  if (per == 0 || connectivity.size() % per != 0) std::abort();
  for (std::size_t i : connectivity)
    if (i >= nodes) std::abort();
}

void structural(const std::string& text, bool gmsh, int dim) {
  std::istringstream in(text);
  try {
    const fsi::StructuralMesh m = fsi::readStructuralMesh(in, gmsh ? "fuzz.msh" : "fuzz.inp", dim);
    checkIndices(m.connectivity, static_cast<std::size_t>(fsi::elementNodes(m.type)),
                 m.nodes.size());
    if (m.ids.size() != m.nodes.size()) std::abort();
    for (const auto& f : m.surface)
      for (std::size_t i : f)
        if (i >= m.nodes.size()) std::abort();
  } catch (const fsi::Error&) {
  }
}

/// readGmshMesh on the text, through a memfd file. The dimension is the
/// file's: 2D first, then 3D when the file is a 3D mesh.
void solid(const std::string& text, int order) {
  const int fd = memfd_create("fuzz.msh", 0);
  if (fd < 0) std::abort();
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n <= 0) std::abort();
    done += static_cast<std::size_t>(n);
  }
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  for (int dim : {2, 3}) {
    try {
      const fsi::SolidMesh m = fsi::readGmshMesh(path, dim, order);
      checkIndices(m.connectivity, static_cast<std::size_t>(fsi::elementNodes(m.type)),
                   m.nodes.size());
      for (const auto& [name, facets] : m.groups)
        for (const fsi::Facet& f : facets) {
          if (f.element >= m.elementCount()) std::abort();
          for (std::size_t i : f.corners)
            if (i >= m.nodes.size()) std::abort();
        }
      break;
    } catch (const fsi::Error& e) {
      // Only a mesh of the other dimension is worth a second read.
      if (std::string(e.what()).find("D mesh; the case is") == std::string::npos) break;
    }
  }
  close(fd);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fsi::initialize(nullptr, nullptr);  // PETSc and MPI, once, before the first input
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const bool gmsh = text.find("$MeshFormat") != std::string::npos;
  structural(text, gmsh, 2);
  structural(text, gmsh, 3);
  if (gmsh) solid(text, 1 + static_cast<int>(size % 2));
  return 0;
}
