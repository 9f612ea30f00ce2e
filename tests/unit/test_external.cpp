// The external structure (an external code's, fsi::Participant): its
// closed interface mesh, the affine ties of the interface particles to the
// mesh's nodes (rigid motions exact, force and moment kept), and the
// coupled step against the same plate as a rigid body of sphfsi's own.
#include <gtest/gtest.h>

#include <cmath>
#include <fsi/Case.hpp>
#include <fsi/Coupler.hpp>
#include <fsi/Error.hpp>
#include <random>

#include "../../libfsi/src/external/ExternalStructure.hpp"
#include "../../libfsi/src/mesh/SurfaceMesh.hpp"

namespace {

using fsi::Vec3;

fsi::SurfaceMesh rectangle(double x0, double y0, double x1, double y1) {
  return fsi::SurfaceMesh(2, {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}},
                          {{{0, 1, 0}}, {{1, 2, 0}}, {{2, 3, 0}}, {{3, 0, 0}}}, "rectangle");
}

/// A box [0, a] x [0, b] x [0, c] as 12 outward triangles.
fsi::SurfaceMesh box3(double a, double b, double c, bool inward = false) {
  std::vector<Vec3> n;
  for (int k = 0; k < 8; ++k) n.push_back({(k & 1) * a, ((k >> 1) & 1) * b, ((k >> 2) & 1) * c});
  std::vector<std::array<std::size_t, 3>> f{{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                                            {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                                            {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  if (inward)
    for (auto& t : f) std::swap(t[1], t[2]);
  return fsi::SurfaceMesh(3, n, f, "box");
}

/// A rigid motion: rotation by angle about unit axis, then translation.
Vec3 rigid(const Vec3& x, const Vec3& axis, double angle, const Vec3& shift) {
  const double c = std::cos(angle), s = std::sin(angle);
  const double d = axis[0] * x[0] + axis[1] * x[1] + axis[2] * x[2];
  const Vec3 cr{axis[1] * x[2] - axis[2] * x[1], axis[2] * x[0] - axis[0] * x[2],
                axis[0] * x[1] - axis[1] * x[0]};
  Vec3 out;
  for (int i = 0; i < 3; ++i) out[i] = x[i] * c + cr[i] * s + axis[i] * d * (1 - c) + shift[i];
  return out;
}

TEST(SurfaceMesh, RejectsOpenUnknownAndDegenerateMeshes) {
  const std::vector<Vec3> sq{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  auto msg = [&](std::vector<std::array<std::size_t, 3>> f) {
    try {
      fsi::SurfaceMesh m(2, sq, f, "mesh");
    } catch (const fsi::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg({{{0, 1, 0}}, {{1, 2, 0}}, {{2, 3, 0}}}).find("not closed"), std::string::npos);
  EXPECT_NE(msg({{{0, 1, 0}}, {{1, 2, 0}}, {{2, 7, 0}}, {{7, 0, 0}}}).find("names node 7"),
            std::string::npos);
  EXPECT_NE(msg({{{0, 0, 0}}}).find("to itself"), std::string::npos);
  // Either orientation is accepted, and encloses the same area.
  EXPECT_NEAR(rectangle(0, 0, 2, 1).volume(), 2.0, 1e-15);
  EXPECT_NEAR(box3(1, 2, 3).volume(), 6.0, 1e-14);
  EXPECT_NEAR(box3(1, 2, 3, true).volume(), 6.0, 1e-14);
}

// The loads' map onto the wetted facet only: random forces at the lattice
// points of a 2D rectangle and a 3D box keep their total force and their
// moment about the origin on the nodes, and each point's load lands on its
// nearest facet's nodes alone.
TEST(SurfaceMesh, FacetLoadsKeepForceAndMomentOnTheFacetsNodes) {
  for (int dim : {2, 3}) {
    const fsi::SurfaceMesh m = dim == 2 ? rectangle(0, 0, 1, 0.3) : box3(1, 0.3, 0.4);
    std::vector<Vec3> pts, ghosts;
    m.latticePoints(0.05, 3, pts, ghosts);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Vec3> nodal(m.nodes().size(), Vec3{});
    Vec3 F{}, M{}, Fn{}, Mn{};
    for (const Vec3& x : pts) {
      std::size_t f = 0;
      m.nearest(x, f);
      const fsi::FacetLoadTie t = m.facetLoadTie(f, x);
      const Vec3 force{u(rng), u(rng), dim == 3 ? u(rng) : 0.0};
      std::vector<Vec3> one(m.nodes().size(), Vec3{});
      fsi::SurfaceMesh::addLoad(t, force, one);
      for (std::size_t a = 0; a < one.size(); ++a) {
        bool onFacet = false;
        for (int j = 0; j < dim; ++j) onFacet = onFacet || m.facet(f)[j] == a;
        if (!onFacet) {
          ASSERT_EQ(one[a], (Vec3{})) << "node " << a << " off the facet";
        }
        for (int d = 0; d < 3; ++d) nodal[a][d] += one[a][d];
      }
      for (int d = 0; d < 3; ++d) F[d] += force[d];
      M[0] += x[1] * force[2] - x[2] * force[1];
      M[1] += x[2] * force[0] - x[0] * force[2];
      M[2] += x[0] * force[1] - x[1] * force[0];
    }
    for (std::size_t a = 0; a < nodal.size(); ++a) {
      const Vec3& x = m.nodes()[a];
      const Vec3& f = nodal[a];
      for (int d = 0; d < 3; ++d) Fn[d] += f[d];
      Mn[0] += x[1] * f[2] - x[2] * f[1];
      Mn[1] += x[2] * f[0] - x[0] * f[2];
      Mn[2] += x[0] * f[1] - x[1] * f[0];
    }
    // Round-off: each point's weights and couple forces are O(1) (the
    // projection lies on its facet, the couple arm is at most 3 dp), summed
    // over the points.
    const double tol = 100.0 * static_cast<double>(pts.size()) * 2.2e-16;
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(Fn[d], F[d], tol) << "dim " << dim;
      EXPECT_NEAR(Mn[d], M[d], tol) << "dim " << dim;
    }
  }
}

// A thin plate (2 cm, 4 particles thick) carries a pressure on its top
// face only: its interface's nodal forces keep the total, and none reaches
// the dry bottom face's nodes (the affine tie to the facet's apex, which is
// the motion's map, put about 16 % of the wet face's load there).
TEST(ExternalStructure, AThinPlatesDryFaceGetsNoneOfTheWetFacesLoad) {
  // 21 nodes along the top face, 21 along the bottom, anticlockwise.
  std::vector<Vec3> nodes;
  for (int i = 0; i <= 20; ++i) nodes.push_back({0.01 * i, 0.0, 0.0});
  for (int i = 20; i >= 0; --i) nodes.push_back({0.01 * i, 0.02, 0.0});
  std::vector<std::array<std::size_t, 3>> facets;
  for (std::size_t k = 0; k < nodes.size(); ++k) facets.push_back({k, (k + 1) % nodes.size(), 0});
  fsi::ExternalStructure plate("plate", fsi::SurfaceMesh(2, nodes, facets, "plate"), 0.005, 3);
  fsi::InterfaceLoads L;
  double total = 0.0;
  const auto& pts = plate.referencePoints();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    // The water's pressure on the particles of the top layer away from the
    // ends (their nearest facet is the top face).
    if (pts[k][1] < 0.0175 || pts[k][0] < 0.02 || pts[k][0] > 0.18) continue;
    L.point.push_back(k);
    L.position.push_back(pts[k]);
    L.pressure.push_back({0.0, -1.0, 0.0});
    L.viscous.push_back({0.0, 0.0, 0.0});
    total += 1.0;
  }
  ASSERT_GT(total, 10.0);
  plate.setLoads(L);
  const std::vector<Vec3>& f = plate.nodalForces();
  double top = 0.0;
  for (std::size_t a = 0; a < f.size(); ++a) {
    if (nodes[a][1] == 0.0) {
      EXPECT_EQ(f[a][1], 0.0) << "bottom node " << a;  // dry: nothing
    } else {
      top += f[a][1];
    }
  }
  EXPECT_NEAR(top, -total, 1e-12 * total);
}

TEST(SurfaceMesh, InsideByWindingNumber) {
  const fsi::SurfaceMesh r = rectangle(0, 0, 2, 1);
  EXPECT_TRUE(r.inside({1.0, 0.5, 0}));
  EXPECT_FALSE(r.inside({2.1, 0.5, 0}));
  const fsi::SurfaceMesh b = box3(1, 2, 3, true);
  EXPECT_TRUE(b.inside({0.5, 1.9, 2.9}));
  EXPECT_FALSE(b.inside({0.5, 2.1, 1.0}));
}

// The ties: a point is the affine image of its nodes, so every rigid
// motion of the nodes moves it rigidly (to round-off, 1e-15 m at 1 m); and
// the transpose map keeps force and moment (4 n eps |f|).
TEST(SurfaceMesh, TiesMoveRigidlyAndKeepForceAndMoment) {
  for (int dim : {2, 3}) {
    const fsi::SurfaceMesh m = dim == 2 ? rectangle(0, 0, 1, 0.3) : box3(1, 0.3, 0.4);
    std::vector<Vec3> pts, ghosts;
    m.latticePoints(0.05, 3, pts, ghosts);
    ASSERT_GT(pts.size(), 20u);
    const Vec3 axis = dim == 2 ? Vec3{0, 0, 1} : Vec3{0.48, 0.6, 0.64};
    std::vector<Vec3> moved;
    for (const Vec3& x : m.nodes())
      moved.push_back(rigid(x, axis, 0.7, {0.3, -0.2, dim == 3 ? 0.1 : 0.0}));
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Vec3> nodal(m.nodes().size(), Vec3{});
    Vec3 F{}, M{}, Fn{}, Mn{};
    double fmax = 0.0;
    for (const Vec3& x : pts) {
      std::size_t f = 0;
      m.nearest(x, f);
      const fsi::AffineTie t = m.tie(f, x);
      const Vec3 p = fsi::SurfaceMesh::apply(t, m.nodes());
      const Vec3 q = fsi::SurfaceMesh::apply(t, moved);
      const Vec3 expect = rigid(x, axis, 0.7, {0.3, -0.2, dim == 3 ? 0.1 : 0.0});
      for (int d = 0; d < 3; ++d) {
        EXPECT_NEAR(p[d], x[d], 1e-15);
        EXPECT_NEAR(q[d], expect[d], 2e-15);
      }
      const Vec3 force{u(rng), u(rng), dim == 3 ? u(rng) : 0.0};
      fmax = std::max(fmax, std::abs(force[0]) + std::abs(force[1]) + std::abs(force[2]));
      for (int d = 0; d < 3; ++d) F[d] += force[d];
      M[0] += q[1] * force[2] - q[2] * force[1];
      M[1] += q[2] * force[0] - q[0] * force[2];
      M[2] += q[0] * force[1] - q[1] * force[0];
      for (int j = 0; j < t.count; ++j)
        for (int d = 0; d < 3; ++d) nodal[t.node[j]][d] += t.weight[j] * force[d];
    }
    for (std::size_t a = 0; a < nodal.size(); ++a) {
      const Vec3& x = moved[a];
      const Vec3& f = nodal[a];
      for (int d = 0; d < 3; ++d) Fn[d] += f[d];
      Mn[0] += x[1] * f[2] - x[2] * f[1];
      Mn[1] += x[2] * f[0] - x[0] * f[2];
      Mn[2] += x[0] * f[1] - x[1] * f[0];
    }
    // Weights reach a few units (the apex can be far), so the bound scales
    // with the number of terms, the largest weight sum and |f|.
    const double tol = 4.0 * static_cast<double>(pts.size()) * 10.0 * 2.2e-16 * fmax;
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(Fn[d], F[d], tol) << "dim " << dim;
      EXPECT_NEAR(Mn[d], M[d], 2.0 * tol) << "dim " << dim;
    }
  }
}

// The external plate's interface particles are the rigid box's: the same
// lattice sites, to the bit, in the same order.
TEST(ExternalStructure, ParticlesOfABoxAreTheRigidBodys) {
  fsi::BodySpec b;
  b.box.min = {0.15, 0.06, 0};
  b.box.max = {0.25, 0.12, 0};
  const fsi::BodyPoints body = fsi::bodyPoints<2>(b, 0.005);
  const fsi::ExternalStructure ext("plate", rectangle(0.15, 0.06, 0.25, 0.12), 0.005, 3);
  ASSERT_EQ(ext.referencePoints().size(), body.position.size());
  for (std::size_t k = 0; k < body.position.size(); ++k) {
    for (int d = 0; d < 2; ++d) EXPECT_EQ(ext.referencePoints()[k][d], body.position[k][d]);
    // The ghost offsets have the same length (twice the depth); at points
    // as far from two faces (the diagonals) they may mirror through
    // either.
    const auto len = [](const Vec3& g) { return std::hypot(g[0], g[1]); };
    EXPECT_NEAR(len(ext.referenceGhosts()[k]), len(body.ghost[k]), 1e-15);
  }
}

// A saved state goes back as it was; one of another layout (another mesh's,
// a damaged checkpoint's) is refused before anything is taken from it.
TEST(ExternalStructure, RestoreChecksTheSavedLayout) {
  fsi::ExternalStructure s("plate", rectangle(0.15, 0.06, 0.25, 0.12), 0.005, 3);
  s.endDisplacement()[2] = {1e-3, -2e-3, 0.0};
  s.beginWindow(1e-4);
  s.endWindow();
  const fsi::Structure::State saved = s.saveState();
  fsi::ExternalStructure t("plate", rectangle(0.15, 0.06, 0.25, 0.12), 0.005, 3);
  t.restoreState(saved);
  EXPECT_EQ(t.saveState(), saved);
  for (auto broken : {fsi::Structure::State(saved.begin(), saved.end() - 1),
                      fsi::Structure::State(3, 0.0), fsi::Structure::State{}}) {
    EXPECT_THROW(t.restoreState(broken), fsi::Error);
  }
  fsi::Structure::State lying = saved;
  lying[6] = 1e12;  // "that many mean forces follow"
  EXPECT_THROW(t.restoreState(lying), fsi::Error);
  EXPECT_EQ(t.saveState(), saved);  // nothing changed by the refusals
}

// A window of the external structure: the nodes move linearly in time from
// the state at its start to the one written for its end, and the loads of
// its fluid steps average by their dt (impulse kept); a one-step window
// gives its step's loads as they are.
TEST(ExternalStructure, SubcycledWindowMeansTheImpulse) {
  fsi::ExternalStructure s("plate", rectangle(0.15, 0.06, 0.25, 0.12), 0.005, 3);
  const std::size_t n = s.referencePoints().size();
  fsi::InterfaceLoads L;
  for (std::size_t k = 0; k < n; ++k) {
    L.point.push_back(k);
    L.position.push_back(s.referencePoints()[k]);
    L.pressure.push_back({0.0, 1.0, 0.0});
    L.viscous.push_back({0.5, 0.0, 0.0});
  }
  s.setLoads(L);  // the initial loads (no step yet)
  for (auto& u : s.endDisplacement()) u = {0.0, 0.004, 0.0};
  s.beginWindow(1.0);
  s.advance(0.25);
  fsi::InterfaceState st;
  s.interfaceState(st);
  for (std::size_t k = 0; k < n; ++k)  // a quarter of the way
    EXPECT_NEAR(st.position[k][1], s.referencePoints()[k][1] + 0.001, 1e-16);
  s.setLoads(L);  // the step's loads: 1 N up, 0.5 N along x per particle
  for (auto& f : L.pressure) f = {0.0, 3.0, 0.0};
  s.advance(0.75);
  s.setLoads(L);
  s.endWindow();
  double fx = 0.0, fy = 0.0;
  for (const Vec3& f : s.nodalForces()) fx += f[0], fy += f[1];
  const double N = static_cast<double>(n);
  // Mean: 0.25 * 1 + 0.75 * 3 = 2.5 N per particle up, 0.5 N along x.
  EXPECT_NEAR(fy, 2.5 * N, 1e-12 * N);
  EXPECT_NEAR(fx, 0.5 * N, 1e-12 * N);
  EXPECT_EQ(s.time(), 1.0);
  s.interfaceState(st);
  EXPECT_NEAR(st.position[0][1], s.referencePoints()[0][1] + 0.004, 1e-16);
  // One step: its loads as they are.
  s.beginWindow(0.5);
  s.advance(0.5);
  s.setLoads(L);
  s.endWindow();
  fy = 0.0;
  for (const Vec3& f : s.nodalForces()) fy += f[1];
  EXPECT_NEAR(fy, 3.0 * N, 1e-12 * N);
}

// The external structure as the coupler sees it, driven by the spring
// model of the examples (examples/spring_plate_cpp.cpp), against the same
// plate as sphfsi's own rigid body on its spring: the same particles, the
// same loads and motion step after step, to what the two structure
// integrators differ by (the body's RK4 against the exact step; both
// O(dt^5) per step for the load held constant) and round-off.
TEST(ExternalStructure, CoupledLikeTheRigidBodyItReplaces) {
  const std::string dir = std::string(SPHFSI_SOURCE_DIR) + "/examples/";
  fsi::Case withBody = fsi::loadFullCase(dir + "spring_plate_body.toml");
  fsi::Case fluidOnly = fsi::loadFullCase(dir + "spring_plate.toml");
  fsi::Coupler<2> a(withBody.fluid, withBody.bodies);
  std::vector<std::unique_ptr<fsi::Structure>> others;
  others.push_back(std::make_unique<fsi::ExternalStructure>(
      "plate", rectangle(0.15, 0.06, 0.25, 0.12), 0.005, 3));
  fsi::Coupler<2> b(fluidOnly.fluid, {}, {}, std::move(others));
  auto& ext = dynamic_cast<fsi::ExternalStructure&>(b.structure(0));
  ASSERT_EQ(a.fluid().particles().size(), b.fluid().particles().size());
  // The same particles in the same order: the same initial loads, to the bit.
  for (std::size_t i = 0; i < a.fluid().particles().size(); ++i)
    for (int d = 0; d < 2; ++d)
      ASSERT_EQ(a.fluid().particles().x[d][i], b.fluid().particles().x[d][i]);
  const double m = 3.0, k = 2000.0, g = 9.81;
  double y = 0.0, v = 0.0;
  for (int n = 0; n < 200; ++n) {
    const double dt = b.fluid().nextDt();
    double fy = 0.0;
    for (const Vec3& f : ext.nodalForces()) fy += f[1];
    ASSERT_EQ(a.fluid().nextDt(), dt) << "step " << n;
    // The nodal forces sum to the body's force but for the round-off of
    // the ties' weights (a few units) over some 150 particles of a few N.
    EXPECT_NEAR(fy, a.loads(0).force[1], 1e-12 * std::abs(fy)) << "step " << n;
    const double w = std::sqrt(k / m), yeq = (fy - m * g) / k, d = y - yeq;
    const double c = std::cos(w * dt), s = std::sin(w * dt);
    y = yeq + d * c + (v / w) * s;
    v = v * c - d * w * s;
    for (std::size_t i = 0; i < ext.nodeCount(); ++i) {
      ext.endDisplacement()[i] = {0.0, y, 0.0};
      ext.endVelocity()[i] = {0.0, v, 0.0};
    }
    ext.beginWindow(dt);
    a.step();
    b.step();
    ext.endWindow();
    // Round-off of the two position updates (body: c + R r; here X + u),
    // ~1e-17 m, with no time to grow in 200 steps.
    EXPECT_NEAR(a.body(0).position()[1] - 0.09, y, 1e-15) << "step " << n;
  }
  const auto& pa = a.fluid().particles();
  const auto& pb = b.fluid().particles();
  double dx = 0.0;
  for (std::size_t i = 0; i < pa.size(); ++i)
    for (int d = 0; d < 2; ++d) dx = std::max(dx, std::abs(pa.x[d][i] - pb.x[d][i]));
  EXPECT_LT(dx, 1e-15);
}

}  // namespace
