// Point probes: SPH interpolation of pressure and velocity.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <sph/Geometry.hpp>
#include <sph/Probes.hpp>
#include <sph/Simulation.hpp>

#include "TestUtil.hpp"

namespace {

/// A regular lattice of fluid in [0, n dp]^D carrying the linear velocity
/// field u(x) = u0 + G x and a uniform density.
template <int D>
sph::Simulation<D> linearField(int n, double dp, const sph::CaseParams& prm) {
  auto P = sphtest::cloud<D>(n, dp, 3);
  for (std::size_t i = 0; i < P.size(); ++i) {
    for (int d = 0; d < D; ++d) P.x[d][i] = (std::floor(P.x[d][i] / dp) + 0.5) * dp;  // lattice
    P.rho[i] = 1002.0;
    P.v[0][i] = 1.0 + 2.0 * P.x[1][i];
    P.v[1][i] = -0.5 + 3.0 * P.x[0][i];
    if constexpr (D == 3) P.v[2][i] = 0.25 - 1.0 * P.x[2][i];
  }
  return sph::Simulation<D>(prm, P);
}

template <int D>
void velocityOfLinearField() {
  const double dp = 0.05;
  auto prm = sphtest::params(D, dp);
  // Each probe built whole (not a reused spec reassigned: g++ 12 then raises
  // a false -Wrestrict on the string assignment).
  const auto probe = [](const char* name, sph::ProbeSpec::Type type, std::array<double, 3> x) {
    sph::ProbeSpec pr;
    pr.name = name;
    pr.type = type;
    pr.position = x;
    return pr;
  };
  prm.probes.push_back(probe("u", sph::ProbeSpec::Type::Velocity,
                             {0.3115, 0.2870, 0.3040}));  // inside, off the lattice
  prm.probes.push_back(probe("p", sph::ProbeSpec::Type::Pressure, {0.3115, 0.2870, 0.3040}));
  prm.probes.push_back(
      probe("dry", sph::ProbeSpec::Type::Velocity, {1.4, 1.4, 1.4}));  // no fluid within 2h
  const auto sim = linearField<D>(D == 2 ? 14 : 12, dp, prm);

  const auto cols = sph::probeColumns(sim.params());
  ASSERT_EQ(cols.size(), static_cast<std::size_t>(2 * D + 1));
  EXPECT_EQ(cols[0], "u_vx");
  EXPECT_EQ(cols[D - 1], D == 2 ? "u_vy" : "u_vz");
  EXPECT_EQ(cols[D], "p");
  EXPECT_EQ(cols[D + 1], "dry_vx");

  const auto v = sph::evaluateProbes(sim);
  ASSERT_EQ(v.size(), cols.size());
  const double expect[3] = {1.0 + 2.0 * 0.2870, -0.5 + 3.0 * 0.3115, 0.25 - 1.0 * 0.3040};
  // Shepard interpolation reproduces a constant exactly; for a linear field
  // its error is the gradient times the kernel-weighted mean offset of the
  // neighbours from the point, a small fraction of dp on a full lattice.
  // Bound: |G| dp / 10 with |G| <= 3, i.e. 0.015 m/s on values ~1 m/s.
  const double tol = 3.0 * dp / 10.0;
  for (int d = 0; d < D; ++d) EXPECT_NEAR(v[static_cast<std::size_t>(d)], expect[d], tol);
  // Uniform density: the pressure probe returns the EOS pressure of it
  // (the probes sum in double: relative 1e-9).
  const double p = sim.eos().pressure(1002.0);
  EXPECT_NEAR(v[D], p, 1e-9 * p);
  for (int d = 0; d < D; ++d) EXPECT_TRUE(std::isnan(v[static_cast<std::size_t>(D + 1 + d)]));
}

TEST(Probes, VelocityOfLinearField2D) { velocityOfLinearField<2>(); }
TEST(Probes, VelocityOfLinearField3D) { velocityOfLinearField<3>(); }

// The face a wall-pressure probe reads: a tank's inner faces (no lid when
// open), a block's outer faces, the nearest within reach on the fluid side.
TEST(WallFaces, FoundOnTheWettedSideOnly) {
  sph::CaseParams p;
  p.dimension = 2;
  sph::WallSpec tank, block;
  tank.box.max = {1.0, 0.5, 0.0};
  block.shape = sph::WallSpec::Shape::Block;
  block.box.min = {0.4, 0.0, 0.0};
  block.box.max = {0.5, 0.2, 0.0};
  p.walls = {tank, block};
  EXPECT_EQ(sph::wallFaces(p).size(), 3u + 4u);  // open top: 3 tank faces
  const double dp = 0.01;
  auto at = [&](double x, double y) { return sph::wallFaceAt(p, {x, y, 0.0}, dp); };
  auto far = at(1.0, 0.2);  // on the far wall's face
  ASSERT_TRUE(far);
  EXPECT_EQ(far->wall, 0u);
  EXPECT_EQ(far->axis, 0);
  EXPECT_EQ(far->normal, -1.0);  // the fluid is at smaller x
  EXPECT_NEAR(far->distance({0.99, 0.2, 0.0}), 0.01, 1e-15);
  EXPECT_TRUE(at(0.995, 0.2));   // within dp in the fluid
  EXPECT_FALSE(at(0.985, 0.2));  // more than dp off
  EXPECT_FALSE(at(1.005, 0.2));  // inside the wall
  auto bed = at(0.2, 0.0);
  ASSERT_TRUE(bed);
  EXPECT_EQ(bed->axis, 1);
  EXPECT_EQ(bed->normal, 1.0);
  EXPECT_FALSE(at(0.2, 0.5));  // the open top is no face
  auto side = at(0.5, 0.1);    // the block's right face, fluid at larger x
  ASSERT_TRUE(side);
  EXPECT_EQ(side->wall, 1u);
  EXPECT_EQ(side->normal, 1.0);
  EXPECT_FALSE(at(0.45, 0.1));  // inside the block
  auto top = at(0.45, 0.205);   // above the block, within dp
  ASSERT_TRUE(top);
  EXPECT_EQ(top->axis, 1);
  EXPECT_EQ(top->normal, 1.0);
  EXPECT_FALSE(at(0.6, 0.205));  // beside the block's top face, not over it
  p.walls[0].open_top = false;
  EXPECT_TRUE(at(0.2, 0.5));
}

}  // namespace
