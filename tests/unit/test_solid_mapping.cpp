// The map between an elastic solid's nodes and its interface particles:
// forces conservatively (total force and moment kept to round-off), motion
// consistently (rigid translations and rotations reproduced exactly), on a
// flat plate and on a curved Gmsh surface (a quarter annulus, read through
// DMPlex).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fsi/ElasticStructure.hpp>
#include <fsi/Error.hpp>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

using fsi::Vec3;

fsi::SolidSpec plateSpec() {
  fsi::SolidSpec s;
  s.solid.name = "plate";
  s.solid.mesh = fsi::plateMesh({0.2, 0.0, 0}, {0.21, 0.08, 0}, 2, 8, 2);
  s.solid.material = {fsi::MaterialParams::Model::StVenantKirchhoff, 1e7, 0.4, 1100.0};
  s.solid.constraints.push_back({"ymax", {0, 0, 0}, 0.0});
  s.wetted = {"xmin", "ymin"};
  s.layers = 3;
  return s;
}

fsi::SolidSpec ringSpec() {
  fsi::SolidSpec s;
  s.solid.name = "ring";
  s.solid.mesh = fsi::readGmshMesh(SPHFSI_SOURCE_DIR "/tests/data/ring2d.msh", 2, 2);
  s.solid.material = {fsi::MaterialParams::Model::NeoHookean, 1e7, 0.3, 1100.0};
  s.solid.constraints.push_back({"ends", {0, 0, 0}, 0.0});
  s.wetted = {"inner"};
  s.layers = 3;
  return s;
}

/// Scale of round-off in a sum of n terms of size s: n eps s (a bound on
/// the accumulated rounding of the loads' reordering into the nodes).
double roundoff(std::size_t n, double s) { return 4.0 * static_cast<double>(n) * 2.2e-16 * s; }

/// Deforms the solid by a random displacement field (up to 1 mm), at rest,
/// so that its interface points are off their reference positions; returns
/// the field, and the points' state in `now`.
std::vector<double> deformRandomly(fsi::ElasticStructure& st, std::mt19937& rng,
                                   fsi::InterfaceState& now) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> u(st.solid().dofs()), v(st.solid().dofs(), 0.0);
  for (double& x : u) x = 1e-3 * U(rng);
  st.solid().setState(u, v);
  st.interfaceState(now);
  return u;
}

void checkConservative(fsi::SolidSpec spec, double dp) {
  fsi::ElasticStructure st(spec, dp);
  const std::size_t n = st.referencePoints().size();
  ASSERT_GT(n, 10u);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  fsi::InterfaceState now;
  const std::vector<double> u = deformRandomly(st, rng, now);
  fsi::InterfaceLoads L;
  for (std::size_t k = 0; k < n; ++k) {
    L.point.push_back(k);
    L.position.push_back(now.position[k]);
    L.pressure.push_back({U(rng), U(rng), 0.0});
    L.viscous.push_back({0.1 * U(rng), 0.1 * U(rng), 0.0});
  }
  st.setLoads(L);
  Vec3 F{}, Fn{};
  double M = 0.0, Mn = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double fx = L.pressure[k][0] + L.viscous[k][0], fy = L.pressure[k][1] + L.viscous[k][1];
    F[0] += fx;
    F[1] += fy;
    M += now.position[k][0] * fy - now.position[k][1] * fx;
  }
  const auto& f = st.nodalForces();
  const auto& nodes = st.solid().mesh().nodes;
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    const double x = nodes[a][0] + u[2 * a], y = nodes[a][1] + u[2 * a + 1];
    Fn[0] += f[2 * a];
    Fn[1] += f[2 * a + 1];
    Mn += x * f[2 * a + 1] - y * f[2 * a];
  }
  const double scaleF = static_cast<double>(n), scaleM = scaleF * 0.2;
  EXPECT_NEAR(Fn[0], F[0], roundoff(n, scaleF));
  EXPECT_NEAR(Fn[1], F[1], roundoff(n, scaleF));
  EXPECT_NEAR(Mn, M, roundoff(n, scaleM));
}

void checkConsistent(fsi::SolidSpec spec, double dp) {
  fsi::ElasticStructure st(spec, dp);
  const auto& nodes = st.solid().mesh().nodes;
  // A rigid motion: rotation by 0.5 rad about the origin, then a
  // translation c; angular velocity w about the origin, velocity vc.
  const double th = 0.5, c0 = 0.03, c1 = -0.02, w = 2.0, v0 = 0.1, v1 = 0.3;
  const double cs = std::cos(th), sn = std::sin(th);
  std::vector<double> u(st.solid().dofs()), v(st.solid().dofs());
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    const double X = nodes[a][0], Y = nodes[a][1];
    const double x = cs * X - sn * Y + c0, y = sn * X + cs * Y + c1;
    u[2 * a] = x - X;
    u[2 * a + 1] = y - Y;
    v[2 * a] = v0 - w * (y - c1);
    v[2 * a + 1] = v1 + w * (x - c0);
  }
  st.solid().setState(u, v);
  fsi::InterfaceState s;
  st.interfaceState(s);
  const auto& P = st.referencePoints();
  for (std::size_t k = 0; k < P.size(); ++k) {
    const double x = cs * P[k][0] - sn * P[k][1] + c0, y = sn * P[k][0] + cs * P[k][1] + c1;
    // Exact but for round-off in sum_a N_a x_a (coordinates ~0.2 m).
    EXPECT_NEAR(s.position[k][0], x, 1e-15 * 64) << k;
    EXPECT_NEAR(s.position[k][1], y, 1e-15 * 64) << k;
    EXPECT_NEAR(s.velocity[k][0], v0 - w * (y - c1), 1e-15 * 64) << k;
    EXPECT_NEAR(s.velocity[k][1], v1 + w * (x - c0), 1e-15 * 64) << k;
  }
}

TEST(SolidMapping, ForcesAreConservativeOnAPlate) { checkConservative(plateSpec(), 0.002); }
TEST(SolidMapping, ForcesAreConservativeOnACurvedGmshSurface) {
  checkConservative(ringSpec(), 0.005);
}
TEST(SolidMapping, MotionIsConsistentOnAPlate) { checkConsistent(plateSpec(), 0.002); }
TEST(SolidMapping, MotionIsConsistentOnACurvedGmshSurface) { checkConsistent(ringSpec(), 0.005); }

// 3D: a box of Hex27 (the elastic_plate3d case's plate), a random
// deformation, random forces; then a rigid rotation about an oblique axis.
TEST(SolidMapping, ForcesAndMotionIn3d) {
  fsi::SolidSpec spec;
  spec.solid.name = "plate3d";
  spec.solid.mesh = fsi::boxMesh({0.5, 0.05, 0.0}, {0.52, 0.15, 0.12}, 1, 2, 4, 2);
  spec.solid.material = {fsi::MaterialParams::Model::NeoHookean, 2e6, 0.4, 1100.0};
  spec.solid.constraints.push_back({"zmin", {0, 0, 0}, 0.0});
  spec.wetted = {"xmin", "xmax", "ymin", "ymax", "zmax"};
  fsi::ElasticStructure st(spec, 0.01);
  const std::size_t n = st.referencePoints().size();
  ASSERT_GT(n, 100u);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  fsi::InterfaceState now;
  std::vector<double> u = deformRandomly(st, rng, now);
  const std::vector<double> v(st.solid().dofs(), 0.0);
  fsi::InterfaceLoads L;
  Vec3 F{}, M{};
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 f{U(rng), U(rng), U(rng)};
    L.point.push_back(k);
    L.position.push_back(now.position[k]);
    L.pressure.push_back(f);
    L.viscous.push_back({0, 0, 0});
    const Vec3& x = now.position[k];
    for (int d = 0; d < 3; ++d) F[d] += f[d];
    M[0] += x[1] * f[2] - x[2] * f[1];
    M[1] += x[2] * f[0] - x[0] * f[2];
    M[2] += x[0] * f[1] - x[1] * f[0];
  }
  st.setLoads(L);
  Vec3 Fn{}, Mn{};
  const auto& f = st.nodalForces();
  const auto& nodes = st.solid().mesh().nodes;
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    Vec3 x{}, fa{};
    for (int d = 0; d < 3; ++d) {
      x[d] = nodes[a][d] + u[3 * a + d];
      fa[d] = f[3 * a + d];
      Fn[d] += fa[d];
    }
    Mn[0] += x[1] * fa[2] - x[2] * fa[1];
    Mn[1] += x[2] * fa[0] - x[0] * fa[2];
    Mn[2] += x[0] * fa[1] - x[1] * fa[0];
  }
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(Fn[d], F[d], roundoff(n, static_cast<double>(n)));
    EXPECT_NEAR(Mn[d], M[d], roundoff(n, 0.5 * static_cast<double>(n)));
  }
  // Rigid rotation by 0.4 rad about the axis (1, 2, 2)/3 through the origin.
  const double th = 0.4, c = std::cos(th), s = std::sin(th);
  const double k[3] = {1.0 / 3, 2.0 / 3, 2.0 / 3};
  double R[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R[i][j] = (i == j ? c : 0.0) + (1 - c) * k[i] * k[j];
  R[0][1] -= s * k[2];
  R[0][2] += s * k[1];
  R[1][0] += s * k[2];
  R[1][2] -= s * k[0];
  R[2][0] -= s * k[1];
  R[2][1] += s * k[0];
  for (std::size_t a = 0; a < nodes.size(); ++a)
    for (int i = 0; i < 3; ++i) {
      double x = 0.0;
      for (int j = 0; j < 3; ++j) x += R[i][j] * nodes[a][j];
      u[3 * a + i] = x - nodes[a][i];
    }
  st.solid().setState(u, v);
  st.interfaceState(now);
  const auto& P = st.referencePoints();
  for (std::size_t q = 0; q < n; ++q)
    for (int i = 0; i < 3; ++i) {
      double x = 0.0;
      for (int j = 0; j < 3; ++j) x += R[i][j] * P[q][j];
      EXPECT_NEAR(now.position[q][i], x, 1e-15 * 64) << q;
    }
}

TEST(SolidMapping, PointsFillTheWettedLayerOnly) {
  // The plate is 10 mm thick: at dp = 2 mm there are 5 sites across, and
  // 3 layers from the wetted x = 0.2 face (and the bottom) are taken.
  fsi::ElasticStructure st(plateSpec(), 0.002);
  for (const Vec3& p : st.referencePoints()) {
    const double depth = std::min(p[0] - 0.2, p[1]);
    EXPECT_LT(depth, 3 * 0.002);
    EXPECT_TRUE(st.covers(p));
  }
  EXPECT_FALSE(st.covers({0.199, 0.04, 0.0}));
  // 3 columns x 40 rows, plus the 2 sites of the 2 remaining columns in
  // the bottom 3 rows.
  EXPECT_EQ(st.referencePoints().size(), 3u * 40u + 2u * 3u);
}

TEST(SolidMapping, GmshGroupsAreReadByName) {
  const fsi::SolidMesh m = fsi::readGmshMesh(SPHFSI_SOURCE_DIR "/tests/data/ring2d.msh", 2, 2);
  EXPECT_EQ(m.type, fsi::ElementType::Tri6);
  EXPECT_EQ(m.groupList(), "ends, inner, outer");
  // The inner arc's nodes (midside nodes included) all lie at r = 0.1
  // within the polygon's chord error.
  for (std::size_t a : m.groupNodes("inner")) {
    const double r = std::hypot(m.nodes[a][0], m.nodes[a][1]);
    EXPECT_NEAR(r, 0.1, 1e-3);
  }
  try {
    fsi::readGmshMesh(SPHFSI_SOURCE_DIR "/tests/data/ring2d.geo", 2, 2);
    FAIL();
  } catch (const fsi::Error& e) {
    EXPECT_NE(std::string(e.what()).find("ring2d.geo"), std::string::npos) << e.what();
  }
}

// Malformed Gmsh files the mesh fuzz target found (fuzz/corpus/mesh/):
// readGmshMesh answers with an fsi::Error naming the file and line where
// PETSc's reader crashed (SEGV: the beam with a tetrahedron of one node and
// lines cut out after it), and returns where it spun for minutes (the ring
// with a $PhysicalNames count of 2e9 that the file does not hold, after
// the sections PETSc reads).
TEST(SolidMapping, MalformedGmshFilesAreErrors) {
  const std::string corpus = SPHFSI_SOURCE_DIR "/fuzz/corpus/mesh/";
  // The message readGmshMesh throws for a file (empty if it reads it).
  auto errorOf = [](const std::string& path) {
    try {
      fsi::readGmshMesh(path, 3, 1);
    } catch (const fsi::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string cut = errorOf(corpus + "petsc_crash_cut_tet.msh");
  EXPECT_NE(cut.find("petsc_crash_cut_tet.msh:703: error: an element of "
                     "Gmsh type 4 has 1 nodes; the type has 4"),
            std::string::npos)
      << cut;
  // An element naming a node the file lacks.
  std::ifstream in(SPHFSI_SOURCE_DIR "/tests/data/beam3d.msh");
  std::vector<std::string> beam;
  for (std::string l; std::getline(in, l);) beam.push_back(l);
  ASSERT_EQ(beam[702], "496 4 2 4 1 156 58 135 133");
  beam[702] = "496 4 2 4 1 156 58 135 9999";
  const std::string p = std::filesystem::temp_directory_path().string() + "/unknown_node.msh";
  {
    std::ofstream out(p);
    for (const std::string& l : beam) out << l << "\n";
  }
  const std::string unknown = errorOf(p);
  EXPECT_NE(unknown.find("unknown_node.msh:703: error: an element names node "
                         "9999, which no node block defines"),
            std::string::npos)
      << unknown;
  // $PhysicalNames right after $EndMeshFormat, where PETSc reads it: a name
  // not in quotes from its start made PETSc copy a negative length (ASan,
  // the fuzz target's find), a long one would overrun its 130 bytes, a
  // count the file does not hold would be allocated.
  const std::string quote = errorOf(corpus + "petsc_crash_physical_name.msh");
  EXPECT_NE(quote.find("petsc_crash_physical_name.msh:6: error: a physical name is not one "
                       "name in double quotes"),
            std::string::npos)
      << quote;
  // Node blocks fewer than the file holds (and the section cut short): PETSc
  // read on by its counts and allocated 4 GB (the fuzz target's OOM). The
  // check reads by the same counts and finds no $EndNodes after them.
  const std::string blocks = errorOf(corpus + "petsc_oom_node_blocks.msh");
  EXPECT_NE(blocks.find("petsc_oom_node_blocks.msh:"), std::string::npos) << blocks;
  EXPECT_NE(blocks.find(": error: expected $EndNodes"), std::string::npos) << blocks;
  auto withNames = [](const std::string& file, const std::vector<std::string>& names) {
    std::ifstream src(SPHFSI_SOURCE_DIR "/fuzz/corpus/mesh/square_v22.msh");
    std::vector<std::string> lines;
    for (std::string l; std::getline(src, l);) lines.push_back(l);
    const std::string path = std::filesystem::temp_directory_path().string() + "/" + file;
    std::ofstream out(path);
    bool skip = false;  // the file's own names
    for (std::size_t k = 0; k < lines.size(); ++k) {
      skip = skip || lines[k] == "$PhysicalNames";
      if (!skip) out << lines[k] << "\n";
      if (lines[k] == "$EndPhysicalNames") skip = false;
      if (lines[k] == "$EndMeshFormat") {
        out << "$PhysicalNames\n";
        for (const std::string& n : names) out << n << "\n";
        out << "$EndPhysicalNames\n";
      }
    }
    return path;
  };
  // As Gmsh writes them: read.
  EXPECT_NO_THROW(
      fsi::readGmshMesh(withNames("names_ok.msh", {"1", "2 7 \"gate: rubber\""}), 2, 1));
  const std::string longName =
      errorOf(withNames("names_long.msh", {"1", "2 7 \"" + std::string(128, 'a') + "\""}));
  EXPECT_NE(longName.find("names_long.msh:6: error: a physical name is longer than Gmsh's 127"),
            std::string::npos)
      << longName;
  const std::string many = errorOf(withNames("names_many.msh", {"2000000000", "2 7 \"a\""}));
  EXPECT_NE(many.find("names_many.msh:"), std::string::npos) << many;
  EXPECT_NE(many.find(": error: "), std::string::npos) << many;
  const auto start = std::chrono::steady_clock::now();
  const fsi::SolidMesh m = fsi::readGmshMesh(corpus + "physical_names_count.msh", 2, 1);
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
  EXPECT_LT(took.count(), 20.0);  // milliseconds; it was minutes
  EXPECT_EQ(m.groupList(), "1, 2, 3");
}

}  // namespace
