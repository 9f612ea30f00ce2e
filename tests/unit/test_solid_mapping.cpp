// The map between an elastic solid's nodes and its interface particles:
// forces conservatively (total force and moment kept to round-off), motion
// consistently (rigid translations and rotations reproduced exactly), on a
// flat plate and on a curved Gmsh surface (a quarter annulus, read through
// DMPlex).
#include <gtest/gtest.h>

#include <cmath>
#include <fsi/ElasticStructure.hpp>
#include <fsi/Error.hpp>
#include <random>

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

void checkConservative(fsi::SolidSpec spec, double dp) {
  fsi::ElasticStructure st(spec, dp);
  const std::size_t n = st.referencePoints().size();
  ASSERT_GT(n, 10u);
  // Deform the solid (a random displacement field) so the points are not
  // at their reference positions.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> u(st.solid().dofs()), v(st.solid().dofs(), 0.0);
  for (double& x : u) x = 1e-3 * U(rng);
  st.solid().setState(u, v);
  fsi::InterfaceState now;
  st.interfaceState(now);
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

}  // namespace
