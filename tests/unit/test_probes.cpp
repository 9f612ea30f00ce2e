// Point probes: SPH interpolation of pressure and velocity.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sph/Error.hpp>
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

// A box that is no whole number of dp: the lattice rounds it to the
// nearest (1.61 m at dp = 0.02 is 80.5 dp: 81 sites, the far face at
// 1.62 m), and the faces are where the particles are. A probe on the
// case's face (1.61) reads the face the particles make.
TEST(WallFaces, FollowTheLatticeWhereABoxIsNoWholeNumberOfSpacings) {
  sph::CaseParams p;
  p.dimension = 2;
  p.numerics.spacing = 0.02;
  sph::WallSpec tank;
  tank.box.max = {1.61, 0.5, 0.0};
  p.walls = {tank};
  auto far = sph::wallFaceAt(p, {1.61, 0.2, 0.0}, 0.02);
  ASSERT_TRUE(far);
  EXPECT_NEAR(far->plane, 1.62, 1e-12);
  EXPECT_EQ(far->nominal, 1.61);
  EXPECT_NEAR(far->distance({1.61, 0.2, 0.0}), 0.01, 1e-12);  // in the water
  EXPECT_FALSE(sph::wallFaceAt(p, {1.625, 0.2, 0.0}, 0.02));  // behind both
  p.walls[0].box.max[0] = 1.605;  // 80.25 dp: 80 sites, the face at 1.60
  far = sph::wallFaceAt(p, {1.605, 0.2, 0.0}, 0.02);
  ASSERT_TRUE(far);  // on the nominal face, 0.25 dp inside the particles' one
  EXPECT_NEAR(far->plane, 1.60, 1e-12);
}

}  // namespace

namespace {

// A sensor's first-order low-pass filter, integrated exactly over each step
// with the reading held: a unit step from 0 reaches 1 - exp(-t / tau) at
// every step's end, whatever the steps' lengths (here irregular, from 1e-5
// to 1.3e-3 s). Only rounding separates the two (1e-12).
TEST(SensorSeries, StepResponseIsTheFirstOrderLawAtAnySteps) {
  const double fc = 20.0, tau = 1.0 / (2.0 * std::numbers::pi * fc);
  sph::SensorSeries s(fc);
  EXPECT_EQ(s.seed(0.0), 0.0);
  double t = 0.0, last = 0.0;
  for (int n = 0; n < 400; ++n) {
    const double dt = 1e-5 + 1.29e-3 * (0.5 + 0.5 * std::sin(1.7 * n));
    s.add(1.0, dt);
    t += dt;
    // Over a one-step interval the mean and the maximum are the reading
    // (the mean to rounding: y dt / dt).
    EXPECT_NEAR(s.max(), 1.0 - std::exp(-t / tau), 1e-12) << "t = " << t;
    EXPECT_DOUBLE_EQ(s.mean(), s.max());
    last = s.max();
    s.reset();
  }
  EXPECT_GT(t, 0.2);  // 25 tau: the filter has settled at the step's height
  EXPECT_NEAR(last, 1.0, 1e-9);
}

// A sine through the filter: its amplitude falls by 1 / sqrt(1 + (f/fc)^2)
// and its phase lags by atan(f/fc), the first-order transfer function. At
// dt = 1e-4 s (omega dt = 0.006) the held reading's half-step delay changes
// the gain by (omega dt)^2 / 8 ~ 5e-6: held to 1e-4.
TEST(SensorSeries, SineLosesTheFirstOrderGain) {
  for (double ratio : {0.5, 1.0, 3.0}) {  // f / fc
    const double f = 10.0, fc = f / ratio, dt = 1e-4, w = 2.0 * std::numbers::pi * f;
    sph::SensorSeries s(fc);
    s.seed(0.0);
    double hi = -1.0, t = 0.0;
    for (int n = 1; n <= 20000; ++n) {  // 20 periods; the last 10 measured
      t = n * dt;
      s.add(std::sin(w * t), dt);
      if (t > 1.0) hi = std::max(hi, s.max());
      s.reset();
    }
    EXPECT_NEAR(hi, 1.0 / std::sqrt(1.0 + ratio * ratio), 1e-4) << "f/fc = " << ratio;
  }
}

// Unfiltered, an interval's mean is the readings' time average (each
// weighted by its step), its maximum the largest; steps without a reading
// (NaN) count for the span only; reset() starts a new interval; the state
// round-trips (a checkpoint).
TEST(SensorSeries, IntervalMeanAndMaximumOfTheReadings) {
  sph::SensorSeries s;
  s.add(2.0, 0.1);
  s.add(5.0, 0.3);
  s.add(std::numeric_limits<double>::quiet_NaN(), 0.2);
  s.add(-1.0, 0.1);
  EXPECT_DOUBLE_EQ(s.mean(), (2.0 * 0.1 + 5.0 * 0.3 - 1.0 * 0.1) / 0.5);
  EXPECT_EQ(s.max(), 5.0);
  EXPECT_DOUBLE_EQ(s.span(), 0.7);
  sph::SensorSeries copy;
  copy.setState(s.state());
  EXPECT_EQ(copy.mean(), s.mean());
  EXPECT_EQ(copy.max(), s.max());
  s.reset();
  EXPECT_TRUE(std::isnan(s.mean()));
  EXPECT_TRUE(std::isnan(s.max()));
  s.add(std::numeric_limits<double>::quiet_NaN(), 0.1);
  EXPECT_TRUE(std::isnan(s.max()));  // an interval with no reading
  EXPECT_THROW(copy.setState({1.0, 2.0}), sph::Error);
}

// A filtered sensor that goes dry restarts at its next reading, not from
// the value it held before (a pressure probe the water leaves and meets
// again).
TEST(SensorSeries, ADryStepRestartsTheFilter) {
  sph::SensorSeries s(5.0);
  s.seed(100.0);
  s.add(std::numeric_limits<double>::quiet_NaN(), 0.01);
  s.add(3.0, 0.01);
  EXPECT_EQ(s.max(), 3.0);
  s.reset();
  s.add(4.0, 0.01);  // filtered from 3 now
  EXPECT_GT(s.max(), 3.0);
  EXPECT_LT(s.max(), 4.0);
}

}  // namespace
