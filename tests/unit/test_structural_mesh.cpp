// A user's structural mesh for the load export: CalculiX .inp and Gmsh .msh
// (2.2 and 4.1) read with their node numbers, the boundary surface closed
// around the elements, and the errors naming file and line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fsi/Error.hpp>
#include <fsi/NodalLoads.hpp>
#include <fsi/StructuralMesh.hpp>
#include <fstream>
#include <numbers>
#include <sstream>
#include <utility>
#include <vector>

#include "../../libfsi/src/mesh/SurfaceMesh.hpp"

namespace {

const std::string kData = std::string(SPHFSI_SOURCE_DIR) + "/tests/data/";

/// The area (2D) or volume (3D) the boundary surface encloses.
double enclosed(const fsi::StructuralMesh& m) {
  return fsi::SurfaceMesh(m.dim, m.nodes, m.surface, m.path).volume();
}

std::string write(const std::string& name, const std::string& text) {
  const std::string p = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(p) << text;
  return p;
}

std::string error(const std::string& path, int dim) {
  try {
    fsi::readStructuralMesh(path, dim);
  } catch (const fsi::Error& e) {
    return e.what();
  }
  return "";
}

TEST(StructuralMesh, ReadsCalculixInp) {
  const fsi::StructuralMesh m = fsi::readStructuralMesh(kData + "plate2d.inp", 2);
  EXPECT_EQ(m.type, fsi::ElementType::Tri6);
  EXPECT_EQ(m.elementCount(), 80u);
  EXPECT_EQ(m.nodes.size(), 205u);
  EXPECT_EQ(m.ids.front(), 1);
  EXPECT_EQ(m.ids.back(), 205);
  EXPECT_EQ(m.surface.size(), 44u);  // 20 + 20 + 2 + 2 corner-to-corner edges
  // The plate 0.2 m x 0.02 m, straight-sided: exact to round-off.
  EXPECT_NEAR(enclosed(m), 0.004, 1e-15);
}

// A C3D10 element continued over two lines (as ccx and Abaqus write 10+
// nodes), numbered from 100: one tetrahedron, four faces, its volume.
TEST(StructuralMesh, ContinuationLinesAndTheFilesNumbers) {
  const std::string p = write("tet10.inp",
                              "*HEADING\n** one tet\n*NODE\n101, 0, 0, 0\n102, 1, 0, 0\n"
                              "103, 0, 1, 0\n104, 0, 0, 1\n105, .5, 0, 0\n106, .5, .5, 0\n"
                              "107, 0, .5, 0\n108, 0, 0, .5\n109, .5, 0, .5\n110, 0, .5, .5\n"
                              "*ELEMENT, TYPE=C3D10, ELSET=E\n1, 101, 102, 103, 104, 105, 106, "
                              "107, 108,\n109, 110\n*BOUNDARY\n101, 1, 3\n");
  const fsi::StructuralMesh m = fsi::readStructuralMesh(p, 3);
  EXPECT_EQ(m.type, fsi::ElementType::Tet10);
  ASSERT_EQ(m.elementCount(), 1u);
  EXPECT_EQ(m.ids[9], 110);
  EXPECT_EQ(m.surface.size(), 4u);
  EXPECT_NEAR(enclosed(m), 1.0 / 6.0, 1e-15);
}

TEST(StructuralMesh, ErrorsNameFileAndLine) {
  const std::string unknown =
      write("unknown.inp", "*NODE\n1, 0, 0\n2, 1, 0\n3, 0, 1\n*ELEMENT, TYPE=CPS3\n1, 1, 2, 9\n");
  EXPECT_NE(error(unknown, 2).find("unknown.inp:6: error: an element names node 9"),
            std::string::npos)
      << error(unknown, 2);
  const std::string type = write("cpe8.inp", "*NODE\n1, 0, 0\n*ELEMENT, TYPE=CPE8\n");
  EXPECT_NE(error(type, 2).find("cpe8.inp:3: error: element type CPE8 is not supported"),
            std::string::npos)
      << error(type, 2);
  const std::string twice = write("twice.inp", "*NODE\n1, 0, 0\n1, 1, 0\n");
  EXPECT_NE(error(twice, 2).find("twice.inp:3: error: node 1 is defined twice"), std::string::npos);
  EXPECT_NE(error(kData + "no_such_mesh.inp", 2).find("cannot open"), std::string::npos);
  EXPECT_NE(error(kData + "ring2d.geo", 2).find(".inp or a Gmsh .msh"), std::string::npos);
}

// Gmsh: the 2.2 beam (455 tetrahedra) encloses its box exactly; the ring in
// 2.2 and in 4.1 are the same mesh, enclosing the quarter annulus less the
// segments cut off its arcs.
TEST(StructuralMesh, ReadsGmshBothFormats) {
  const fsi::StructuralMesh beam = fsi::readStructuralMesh(kData + "beam3d.msh", 3);
  EXPECT_EQ(beam.type, fsi::ElementType::Tet4);
  EXPECT_EQ(beam.elementCount(), 455u);
  EXPECT_NEAR(enclosed(beam), 1.0 * 0.1 * 0.1, 1e-15);
  const fsi::StructuralMesh r2 = fsi::readStructuralMesh(kData + "ring2d.msh", 2);
  const fsi::StructuralMesh r4 = fsi::readStructuralMesh(kData + "ring2d_v41.msh", 2);
  EXPECT_EQ(r2.type, fsi::ElementType::Tri3);
  EXPECT_EQ(r2.elementCount(), r4.elementCount());
  EXPECT_EQ(r2.surface.size(), r4.surface.size());
  const double annulus = std::numbers::pi * (0.15 * 0.15 - 0.1 * 0.1) / 4.0;
  // Chords of the arcs (lc = 0.012): the area is short by under 0.2 %.
  EXPECT_NEAR(enclosed(r2), annulus, 2e-3 * annulus);
  EXPECT_NEAR(enclosed(r4), enclosed(r2), 1e-15);
}

// The stream reader is the file reader's: the same mesh, and the messages
// naming the path it is given.
TEST(StructuralMesh, ReadsFromAStream) {
  std::ifstream file(kData + "plate2d.inp");
  const fsi::StructuralMesh s = fsi::readStructuralMesh(file, "plate2d.inp", 2);
  const fsi::StructuralMesh m = fsi::readStructuralMesh(kData + "plate2d.inp", 2);
  EXPECT_EQ(s.path, "plate2d.inp");
  EXPECT_EQ(s.ids, m.ids);
  EXPECT_EQ(s.connectivity, m.connectivity);
  EXPECT_EQ(s.surface, m.surface);
  std::istringstream bad("*NODE\n1, 0, x\n");
  try {
    fsi::readStructuralMesh(bad, "mem.inp", 2);
    ADD_FAILURE() << "no error";
  } catch (const fsi::Error& e) {
    EXPECT_NE(std::string(e.what()).find("mem.inp:2: error: a node line must be numbers"),
              std::string::npos)
        << e.what();
  }
  std::istringstream any("");
  EXPECT_THROW(fsi::readStructuralMesh(any, "mesh.vtu", 2), fsi::Error);
}

// An element naming an unknown node is reported on its own line, also when
// it is not the block's first element (the line was that of an earlier
// element's).
TEST(StructuralMesh, AnUnknownNodeIsReportedOnItsElementsLine) {
  const std::string p = write("unknown3.inp",
                              "*NODE\n1, 0, 0\n2, 1, 0\n3, 0, 1\n4, 1, 1\n"
                              "*ELEMENT, TYPE=CPS3\n1, 1, 2, 3\n2, 2, 4, 3\n3, 1, 4, 9\n");
  EXPECT_NE(error(p, 2).find("unknown3.inp:9: error: an element names node 9"), std::string::npos)
      << error(p, 2);
}

// An element whose nodes a keyword line or the end of the file cuts off is
// an error on the element's line (its entries ran on into the next
// element block).
TEST(StructuralMesh, AnElementCutOffIsAnError) {
  const std::string p = write("cut.inp",
                              "*NODE\n1, 0, 0\n2, 1, 0\n3, 0, 1\n4, 1, 1\n"
                              "*ELEMENT, TYPE=CPS3\n1, 1, 2\n*ELEMENT, TYPE=CPS3\n2, 2, 4, 3\n");
  EXPECT_NE(error(p, 2).find("cut.inp:7: error: an element line has 2 nodes; its type has 3"),
            std::string::npos)
      << error(p, 2);
  const std::string end =
      write("end.inp", "*NODE\n1, 0, 0\n2, 1, 0\n3, 0, 1\n*ELEMENT, TYPE=CPS3\n1, 1, 2,\n");
  EXPECT_NE(error(end, 2).find("end.inp:6: error: an element line has 2 nodes"), std::string::npos)
      << error(end, 2);
}

// Counts and numbers in a .msh that are not numbers, or absurd: fsi::Error
// naming the line, not a std::invalid_argument or a std::length_error (or
// an allocation of the count) escaping the reader. Inputs the fuzz target
// found (fuzz/corpus/mesh/).
TEST(StructuralMesh, BadGmshCountsAreErrors) {
  const std::string head = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  const std::string legacy = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
  const std::vector<std::pair<std::string, std::string>> cases{
      {head + "$Nodes\n1 2 1 2\n2 1 0 -1\n", "bad.msh:6: error: node count -1 is negative"},
      {head + "$Nodes\n1 2 1 2\n2 1 0 18446744073709551615\n",
       "bad.msh:6: error: expected whole numbers, got \"18446744073709551615\""},
      {head + "$Nodes\n1 1 1 1\n2 1 0 1\nx\n0 0 0\n", "bad.msh:7: error: expected whole numbers"},
      {legacy + "$Nodes\nmany\n", "bad.msh:5: error: expected whole numbers, got \"many\""},
      {legacy + "$Elements\n99999999999999999999\n", "bad.msh:5: error: expected whole numbers"},
      // An element line with 2^31 - 1 tags (it looped over them) and a
      // node line without coordinates (they were left 0).
      {legacy + "$Nodes\n1\n1 0 0 0\n$EndNodes\n$Elements\n1\n1 2 2147483647 0 1 1 1\n",
       "bad.msh:10: error: an element line shorter than its tags"},
      {legacy + "$Nodes\n1\n1 0 0\n",
       "bad.msh:6: error: a node line without its three coordinates"},
  };
  for (const auto& [text, expect] : cases) {
    std::istringstream in(text);
    try {
      fsi::readStructuralMesh(in, "bad.msh", 2);
      ADD_FAILURE() << "no error for " << text;
    } catch (const fsi::Error& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an fsi::Error: " << e.what() << " for " << text;
    }
  }
}

}  // namespace

namespace {

// NodalLoads on a body that has turned: the nodal forces are the particles'
// forces in the body's axes, and they sum to the resultant force and
// moment about the centre of mass in those axes (to round-off), whatever
// the pose; averaged over the steps added, weighted by dt.
TEST(NodalLoads, SumToTheResultantInTheBodysAxes) {
  const fsi::StructuralMesh m = fsi::readStructuralMesh(kData + "plate2d.inp", 2);
  const fsi::Vec3 c{0.2, 0.09, 0.0};
  std::vector<fsi::Vec3> ref;  // particle sites in the plate, reference configuration
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 4; ++j) ref.push_back({0.1025 + 0.005 * i, 0.0825 + 0.005 * j, 0.0});
  fsi::NodalLoads L(m, ref, 0.005, 3, "test");
  const double a = 0.3;  // the body turned by 0.3 rad about z, moved by (0.01, 0.02)
  const std::array<double, 4> q{std::cos(a / 2), 0.0, 0.0, std::sin(a / 2)};
  fsi::InterfaceLoads il;
  fsi::BodyLoads total;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    const double rx = ref[k][0] - c[0], ry = ref[k][1] - c[1];
    const fsi::Vec3 x{c[0] + 0.01 + std::cos(a) * rx - std::sin(a) * ry,
                      c[1] + 0.02 + std::sin(a) * rx + std::cos(a) * ry, 0.0};
    const double s = static_cast<double>(k);
    const fsi::Vec3 f{std::sin(7.0 * s), 1.0 + std::cos(3.0 * s), 0.0};
    il.point.push_back(k);
    il.position.push_back(x);
    il.pressure.push_back(f);
    il.viscous.push_back({0.1 * f[1], 0.0, 0.0});
    const double fx = f[0] + 0.1 * f[1], fy = f[1];
    total.force[0] += fx;
    total.force[1] += fy;
    total.moment[2] += (x[0] - c[0] - 0.01) * fy - (x[1] - c[1] - 0.02) * fx;
  }
  L.add(il, total, q, 0.25);
  L.add(il, total, q, 0.75);
  std::vector<double> nodal;
  std::array<double, 6> mean{};
  L.mean(nodal, mean);
  // The resultant in the body's axes: R^T F, and Mz unchanged by a turn about z.
  EXPECT_NEAR(mean[0], std::cos(a) * total.force[0] + std::sin(a) * total.force[1], 1e-12);
  EXPECT_NEAR(mean[1], -std::sin(a) * total.force[0] + std::cos(a) * total.force[1], 1e-12);
  EXPECT_NEAR(mean[5], total.moment[2], 1e-12);
  double fx = 0, fy = 0, mz = 0;
  for (std::size_t i = 0; i < L.nodes().size(); ++i) {
    const fsi::Vec3& X = m.nodes[L.nodes()[i]];
    fx += nodal[2 * i];
    fy += nodal[2 * i + 1];
    mz += (X[0] - c[0]) * nodal[2 * i + 1] - (X[1] - c[1]) * nodal[2 * i];
  }
  // Round-off of some 160 forces of order 1 through weights of order 1.
  EXPECT_NEAR(fx, mean[0], 1e-12);
  EXPECT_NEAR(fy, mean[1], 1e-12);
  EXPECT_NEAR(mz, mean[5], 1e-13);
  // A mesh that is not the body's is refused.
  std::vector<fsi::Vec3> far = ref;
  far[0][1] += 0.5;
  EXPECT_THROW(fsi::NodalLoads(m, far, 0.005, 3, "test"), fsi::Error);
}

}  // namespace
