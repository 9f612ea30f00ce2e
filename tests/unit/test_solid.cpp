// The elastic solid alone: a slender cantilever against Euler-Bernoulli
// (static tip deflection, first natural frequency) under mesh refinement,
// a large-deflection cantilever against the elastica, and
// generalized-alpha on one degree of freedom against its exact solution.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fsi/ElasticSolid.hpp>
#include <fsi/Error.hpp>
#include <numbers>

namespace {

using fsi::ElasticSolid;
using fsi::MaterialParams;
using fsi::SolidParams;

constexpr double kL = 1.0, kH = 0.05, kE = 1.0e7, kRho = 1000.0;

SolidParams cantilever2d(int nx, int ny, MaterialParams::Model model, double h = kH) {
  SolidParams p;
  p.name = "beam";
  p.mesh = fsi::plateMesh({0, 0, 0}, {kL, h, 0}, nx, ny, 2);
  p.material = {model, kE, 0.0, kRho};
  p.constraints.push_back({"xmin", {0, 0, 0}, 0.0});
  return p;
}

/// The 3D beam: L x b x h, Hex27 nx x 1 x 1, clamped at x = 0.
SolidParams cantilever3d(int nx, double b, double h, MaterialParams::Model model) {
  SolidParams p;
  p.name = "beam3d";
  p.mesh = fsi::boxMesh({0, 0, 0}, {kL, b, h}, nx, 1, 1, 2);
  p.material = {model, kE, 0.0, kRho};
  p.constraints.push_back({"xmin", {0, 0, 0}, 0.0});
  return p;
}

/// Mean displacement component `component` of the tip face's nodes.
double tipDeflection(const ElasticSolid& s, int component) {
  const auto nodes = s.mesh().groupNodes("xmax");
  double sum = 0.0;
  for (std::size_t n : nodes)
    sum += s.displacement()[n * static_cast<std::size_t>(s.dim()) +
                            static_cast<std::size_t>(component)];
  return sum / static_cast<double>(nodes.size());
}

/// Euler-Bernoulli tip deflection P L^3 / (3 E I) of a unit-depth beam of
/// height h (nu = 0: plane strain and plane stress agree).
double eulerBernoulliTip(double P, double h) {
  const double I = h * h * h / 12.0;
  return P * kL * kL * kL / (3.0 * kE * I);
}

/// First cantilever frequency (beta L = 1.8751) [Hz], depth b.
double eulerBernoulliFrequency(double h, double b) {
  const double I = b * h * h * h / 12.0, A = b * h;
  const double bl = 1.87510407;
  return bl * bl / (2.0 * std::numbers::pi) * std::sqrt(kE * I / (kRho * A * std::pow(kL, 4)));
}

/// Period of the tip's free vibration released from the static shape under
/// a small tip load, from the times of its first three zero crossings.
double freePeriod(ElasticSolid& s, double P, double f0, int component) {
  s.setNodalForces(fsi::tractionLoads(
      s.mesh(), "xmax", component == 1 ? fsi::Vec3{0, P / kH, 0} : fsi::Vec3{0, 0, P / kH}));
  s.solveStatic(1);
  s.setNodalForces(std::vector<double>(s.dofs(), 0.0));
  const double T0 = 1.0 / f0, dt = T0 / 100.0;
  std::vector<double> crossings;
  double prev = tipDeflection(s, component), tprev = s.time();
  while (crossings.size() < 3 && s.time() < 3.0 * T0) {
    s.advance(dt);
    const double y = tipDeflection(s, component);
    if ((prev < 0) != (y < 0)) crossings.push_back(tprev + dt * prev / (prev - y));
    prev = y;
    tprev = s.time();
  }
  if (crossings.size() < 3) return 0.0;
  return crossings[2] - crossings[0];
}

TEST(ElasticSolid, CantileverTipDeflectionConvergesToEulerBernoulli) {
  const double P = 1.0;  // N per metre depth: deflection ~1e-3 L, linear range
  const double ref = eulerBernoulliTip(P, kH);
  // The 2D continuum's limit is the Timoshenko beam's: Euler-Bernoulli
  // plus the shear deflection P L / (kappa G A), kappa = 5/6 (0.15 % here).
  const double timoshenko = ref + P * kL / (5.0 / 6.0 * 0.5 * kE * kH);
  double prevErr = 1e9;
  std::printf("  mesh      tip [m]        EB [m]      error   vs Timoshenko\n");
  for (int k : {1, 2, 4}) {
    ElasticSolid s(cantilever2d(10 * k, k, MaterialParams::Model::Linear));
    s.setNodalForces(fsi::tractionLoads(s.mesh(), "xmax", {0, -P / kH, 0}));
    s.solveStatic(1);
    const double tip = -tipDeflection(s, 1);
    const double err = std::abs(tip - timoshenko) / timoshenko;
    std::printf("  %3dx%-3d %.6e  %.6e  %+.3f%%  %+.4f%%\n", 10 * k, k, tip, ref,
                100 * (tip - ref) / ref, 100 * (tip - timoshenko) / timoshenko);
    // Quadratic elements do not lock in bending: even one element over
    // the height is within the 2 % bound of Euler-Bernoulli.
    EXPECT_NEAR(tip / ref, 1.0, 0.02) << "mesh " << 10 * k << "x" << k;
    // And the error against the continuum's limit falls under refinement.
    EXPECT_LT(err, prevErr) << "mesh " << 10 * k << "x" << k;
    prevErr = err;
  }
}

TEST(ElasticSolid, CantileverFirstFrequencyConvergesToEulerBernoulli) {
  const double f0 = eulerBernoulliFrequency(kH, 1.0);
  double prevF = 0.0, prevChange = 1e9;
  std::printf("  mesh      f1 [Hz]    EB [Hz]   error\n");
  for (int k : {1, 2, 4}) {
    SolidParams p = cantilever2d(10 * k, k, MaterialParams::Model::Linear);
    p.spectral_radius = 1.0;  // no numerical dissipation
    ElasticSolid s(p);
    const double T = freePeriod(s, 1.0, f0, 1);
    ASSERT_GT(T, 0.0);
    const double err = std::abs(1.0 / T - f0) / f0;
    std::printf("  %3dx%-3d %.5f  %.5f  %+.3f%%\n", 10 * k, k, 1.0 / T, f0,
                100 * (1.0 / T - f0) / f0);
    // 3 %: the bound the issue sets. What is left on the finest mesh is
    // rotary inertia and shear (Timoshenko lowers f1 by ~0.2 % at
    // h/L = 1/20) and generalized-alpha's period error at 100 steps per
    // period, about (omega dt)^2 / 12 = 0.3 %.
    EXPECT_LT(err, 0.03) << "mesh " << 10 * k << "x" << k;
    // Converging: each refinement changes f1 less than the one before
    // (to the zero-crossing timing's resolution, 1e-4 relative).
    if (prevF > 0.0) {
      const double change = std::abs(1.0 / T - prevF) / f0;
      EXPECT_LE(change, prevChange + 1e-4);
      prevChange = change;
    }
    prevF = 1.0 / T;
  }
}

/// The elastica of a cantilever under a dead vertical end load, alpha =
/// P L^2 / EI: theta'' = -alpha cos(theta) in s/L, theta(0) = 0,
/// theta'(1) = 0, by shooting on theta'(0) with RK4. Returns the tip's
/// horizontal shortening and vertical deflection over L.
void elastica(double alpha, double& du, double& dv) {
  auto integrate = [&](double k0, double& th1p, double& x, double& y) {
    const int n = 4000;
    const double h = 1.0 / n;
    double th = 0.0, w = k0;
    x = y = 0.0;
    for (int i = 0; i < n; ++i) {
      // state (theta, theta', x, y); x' = cos, y' = sin
      auto f = [&](double a, double b, double out[4]) {
        out[0] = b;
        out[1] = -alpha * std::cos(a);
        out[2] = std::cos(a);
        out[3] = std::sin(a);
      };
      double k1[4], k2[4], k3[4], k4[4];
      f(th, w, k1);
      f(th + 0.5 * h * k1[0], w + 0.5 * h * k1[1], k2);
      f(th + 0.5 * h * k2[0], w + 0.5 * h * k2[1], k3);
      f(th + h * k3[0], w + h * k3[1], k4);
      th += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
      w += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
      x += h / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]);
      y += h / 6 * (k1[3] + 2 * k2[3] + 2 * k3[3] + k4[3]);
    }
    th1p = w;
  };
  double lo = 0.0, hi = alpha, x = 0, y = 0, r = 0;  // theta'(0) in (0, alpha)
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    integrate(mid, r, x, y);
    (r > 0 ? hi : lo) = mid;
  }
  du = 1.0 - x;
  dv = y;
}

TEST(ElasticSolid, LargeDeflectionCantileverFollowsTheElastica) {
  // alpha = 2: the tip turns by ~40 degrees. Bisshopp & Drucker (1945)
  // tabulate v/L = 0.4935, u/L = 0.1606 for it; the shooting solution
  // below reproduces those to their four digits.
  const double alpha = 2.0, h = 0.02;
  double du = 0.0, dv = 0.0;
  elastica(alpha, du, dv);
  EXPECT_NEAR(dv, 0.4935, 2e-4);
  EXPECT_NEAR(du, 0.1606, 2e-4);
  SolidParams p = cantilever2d(40, 2, MaterialParams::Model::StVenantKirchhoff, h);
  ElasticSolid s(p);
  const double EI = kE * h * h * h / 12.0;
  const double P = alpha * EI / (kL * kL);
  s.setNodalForces(fsi::tractionLoads(s.mesh(), "xmax", {0, -P / h, 0}));
  s.solveStatic(10);
  const double v = -tipDeflection(s, 1), u = -tipDeflection(s, 0);
  std::printf("  elastica: v/L %.5f (exact %.5f), u/L %.5f (exact %.5f), Newton %d\n", v, dv, u, du,
              s.newtonIterations());
  // 2 %: the bound. The strain stays below 0.5 % (h/L = 1/50), so
  // St Venant-Kirchhoff is in its valid range and the beam is close to
  // inextensible; the 2D continuum's shear adds ~0.03 %.
  EXPECT_NEAR(v / dv, 1.0, 0.02);
  EXPECT_NEAR(u / du, 1.0, 0.02);
  // The same with the neo-Hookean material (identical at small strain).
  p.material.model = MaterialParams::Model::NeoHookean;
  ElasticSolid n(p);
  n.setNodalForces(fsi::tractionLoads(n.mesh(), "xmax", {0, -P / h, 0}));
  n.solveStatic(10);
  EXPECT_NEAR(-tipDeflection(n, 1) / dv, 1.0, 0.02);
}

// One degree of freedom: a unit square of Q4 (a unit cube of Hex8 in 3D),
// nu = 0, clamped at x = 0, its x = 1 side on rollers (the other
// directions fixed). Stretching the free side by q gives uniform strain q,
// strain energy E q^2 / 2 and kinetic energy rho q'^2 / 6:
// (rho/3) q'' + c q' + E q = 0, omega = sqrt(3 E / rho). Rayleigh damping
// C = alpha M + beta K gives it the damping ratio
// zeta = alpha / (2 omega) + beta omega / 2.
SolidParams oneDof(int dim, double alpha, double beta) {
  SolidParams p;
  p.name = "sdof";
  p.mesh = dim == 2 ? fsi::plateMesh({0, 0, 0}, {1, 1, 0}, 1, 1, 1)
                    : fsi::boxMesh({0, 0, 0}, {1, 1, 1}, 1, 1, 1, 1);
  p.material = {MaterialParams::Model::Linear, 3.0, 0.0, 1.0};  // omega = 3
  p.rayleigh_mass = alpha;
  p.rayleigh_stiffness = beta;
  p.constraints.push_back({"xmin", {0, 0, 0}, 0.0});
  p.constraints.push_back({"xmax", {0, 0, 0}, 0.0, {false, true, true}});
  return p;
}

/// Relative error of q at t = T after n steps from q(0) = q0, q'(0) = 0,
/// against the exact damped solution.
double oneDofError(const SolidParams& p, int n, double zeta) {
  const double omega = 3.0, q0 = 1e-3, T = 2.0 * std::numbers::pi / omega;
  ElasticSolid s(p);
  const std::size_t D = static_cast<std::size_t>(s.dim());
  std::vector<double> u(s.dofs(), 0.0), v(s.dofs(), 0.0);
  const auto tip = s.mesh().groupNodes("xmax");
  for (std::size_t node : tip) u[D * node] = q0;
  s.setState(u, v);
  for (int i = 0; i < n; ++i) s.advance(T / n);
  const double t = s.time(), wd = omega * std::sqrt(1.0 - zeta * zeta);
  const double exact = q0 * std::exp(-zeta * omega * t) *
                       (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t));
  return std::abs(s.displacement()[D * tip[0]] - exact) / q0;
}

TEST(ElasticSolid, GeneralizedAlphaIsSecondOrderOnOneDegreeOfFreedom) {
  for (int dim : {2, 3}) {
    std::vector<double> errors;
    for (int n : {40, 80, 160, 320}) errors.push_back(oneDofError(oneDof(dim, 0.0, 0.0), n, 0.0));
    for (std::size_t k = 1; k < errors.size(); ++k) {
      const double order = std::log2(errors[k - 1] / errors[k]);
      std::printf("  %dD n = %d: error %.3e, order %.2f\n", dim, 40 << k, errors[k], order);
      // Generalized-alpha is second-order accurate (Chung & Hulbert 1993):
      // the measured order within 0.3 of 2 in the asymptotic range.
      EXPECT_NEAR(order, 2.0, 0.3);
    }
  }
}

TEST(ElasticSolid, RayleighDampingGivesItsDampingRatio) {
  // zeta = 0.05 from each term alone, then 0.1 from both.
  const double omega = 3.0;
  struct Case {
    double alpha, beta;
  };
  for (const Case c : {Case{0.3, 0.0}, Case{0.0, 0.1 / omega}, Case{0.3, 0.1 / omega}}) {
    const double zeta = c.alpha / (2 * omega) + c.beta * omega / 2;
    const double err = oneDofError(oneDof(2, c.alpha, c.beta), 320, zeta);
    std::printf("  alpha %.3f, beta %.4f (zeta %.3f): error at T %.2e of q0\n", c.alpha, c.beta,
                zeta, err);
    // The undamped run's error at 320 steps is 5e-6 of q0 (the test
    // above); the damped solution is as smooth: 1e-4 is 20 times that,
    // and a damping ratio 10 % off errs by ~2e-2 (the amplitude after one
    // period is exp(-2 pi zeta) = 0.73).
    EXPECT_LT(err, 1e-4);
  }
}

TEST(ElasticSolid, PrescribedDisplacementStretchesABarUniformly) {
  // A bar 1 x 0.1 on rollers at x = 0 (x fixed) and y = 0 (y fixed), its
  // x = 1 end pulled by 0.01 m: uniform strain 0.01 and, in plane strain
  // with free sides, u_y = -nu / (1 - nu) 0.01 y. Quad9 reproduce the
  // linear field exactly; the constraint rows carry it.
  SolidParams p;
  p.name = "bar";
  p.mesh = fsi::plateMesh({0, 0, 0}, {1, 0.1, 0}, 8, 2, 2);
  p.material = {MaterialParams::Model::Linear, 1e6, 0.3, 1000.0};
  p.constraints.push_back({"xmin", {0, 0, 0}, 0.0, {true, false, false}});
  p.constraints.push_back({"ymin", {0, 0, 0}, 0.0, {false, true, false}});
  p.constraints.push_back({"xmax", {0.01, 0, 0}, 0.0, {true, false, false}});
  ElasticSolid s(p);
  s.solveStatic(1);
  const double nu = 0.3;
  for (std::size_t a = 0; a < s.mesh().nodes.size(); ++a) {
    const auto& X = s.mesh().nodes[a];
    EXPECT_NEAR(s.displacement()[2 * a], 0.01 * X[0], 1e-12) << a;
    EXPECT_NEAR(s.displacement()[2 * a + 1], -nu / (1 - nu) * 0.01 * X[1], 1e-12) << a;
  }
  // Ramped over 0.1 s in a dynamic run: half way at 0.05 s (to the stage
  // equation's O(dt^2) on the cosine ramp), and exactly there after it.
  p.constraints.back().ramp_time = 0.1;
  ElasticSolid d(p);
  const std::size_t end = d.mesh().groupNodes("xmax")[0];
  for (int i = 0; i < 50; ++i) d.advance(1e-3);
  EXPECT_NEAR(d.displacement()[2 * end], 0.005, 0.005 * 1e-3);
  for (int i = 0; i < 150; ++i) d.advance(1e-3);
  EXPECT_NEAR(d.displacement()[2 * end], 0.01, 0.01 * 1e-9);
}

TEST(ElasticSolid, GmshTet10CantileverMatchesEulerBernoulli) {
  // tests/data/beam3d.geo: 1 m x 0.1 m x 0.1 m in 455 tetrahedra (about
  // two across the section), raised to Tet10, clamped on "clamp".
  SolidParams p;
  p.name = "tets";
  p.mesh = fsi::readGmshMesh(SPHFSI_SOURCE_DIR "/tests/data/beam3d.msh", 3, 2);
  EXPECT_EQ(p.mesh.type, fsi::ElementType::Tet10);
  EXPECT_EQ(p.mesh.groupList(), "clamp, sides, tip");
  for (std::size_t a : p.mesh.groupNodes("clamp")) EXPECT_NEAR(p.mesh.nodes[a][0], 0.0, 1e-12);
  p.material = {MaterialParams::Model::Linear, kE, 0.0, kRho};
  p.constraints.push_back({"clamp", {0, 0, 0}, 0.0});
  ElasticSolid s(p);
  const double b = 0.1, h = 0.1, P = 10.0;
  s.setNodalForces(fsi::tractionLoads(s.mesh(), "tip", {0, 0, -P / (b * h)}));
  s.solveStatic(1);
  const auto tip = s.mesh().groupNodes("tip");
  double w = 0.0;
  for (std::size_t a : tip) w -= s.displacement()[3 * a + 2];
  w /= static_cast<double>(tip.size());
  const double ref = P / (3.0 * kE * b * h * h * h / 12.0);
  std::printf("  Tet10 tip %.6e, EB %.6e, error %+.3f%%\n", w, ref, 100 * (w - ref) / ref);
  // 2 %, as for the Hex27 beam (Timoshenko's shear adds 0.6 %).
  EXPECT_NEAR(w / ref, 1.0, 0.02);
}

TEST(ElasticSolid, Cantilever3dMatchesEulerBernoulli) {
  const double b = 0.1, h = 0.1;
  const SolidParams p = cantilever3d(10, b, h, MaterialParams::Model::Linear);
  ElasticSolid s(p);
  const double P = 10.0;
  s.setNodalForces(fsi::tractionLoads(s.mesh(), "xmax", {0, 0, -P / (b * h)}));
  s.solveStatic(1);
  const double I = b * h * h * h / 12.0;
  const double ref = P * kL * kL * kL / (3.0 * kE * I);
  const double tip = -tipDeflection(s, 2);
  std::printf("  3D tip %.6e, EB %.6e, error %+.3f%%\n", tip, ref, 100 * (tip - ref) / ref);
  // 2 %, with Timoshenko's shear 0.6 (h/L)^2 = 0.6 % of it.
  EXPECT_NEAR(tip / ref, 1.0, 0.02);

  SolidParams q = p;
  q.spectral_radius = 1.0;
  ElasticSolid d(q);
  const double f0 = eulerBernoulliFrequency(h, b);
  const double Tp = freePeriod(d, 10.0 * b, f0, 2);
  ASSERT_GT(Tp, 0.0);
  std::printf("  3D f1 %.5f Hz, EB %.5f Hz, error %+.3f%%\n", 1.0 / Tp, f0,
              100 * (1.0 / Tp - f0) / f0);
  EXPECT_NEAR(1.0 / Tp / f0, 1.0, 0.03);
}

TEST(ElasticSolid, LargeDeflectionCantilever3dFollowsTheElastica) {
  // The 2D test's beam as a 3D box, square section h x h, one Hex27 over
  // the section: the same elastica, alpha = P L^2 / EI = 2.
  const double alpha = 2.0, h = 0.02;
  double du = 0.0, dv = 0.0;
  elastica(alpha, du, dv);
  ElasticSolid s(cantilever3d(40, h, h, MaterialParams::Model::StVenantKirchhoff));
  const double EI = kE * h * h * h * h / 12.0;
  const double P = alpha * EI / (kL * kL);
  s.setNodalForces(fsi::tractionLoads(s.mesh(), "xmax", {0, 0, -P / (h * h)}));
  s.solveStatic(10);
  const double w = -tipDeflection(s, 2), u = -tipDeflection(s, 0);
  std::printf("  3D elastica: w/L %.5f (exact %.5f), u/L %.5f (exact %.5f)\n", w, dv, u, du);
  EXPECT_NEAR(w / dv, 1.0, 0.02);  // the 2D test's bound and reasons
  EXPECT_NEAR(u / du, 1.0, 0.02);
}

TEST(ElasticSolid, EachSolidTakesItsOwnPetscOptions) {
  // "-tuned_ts_alpha_radius 0.5" reaches the solid named "tuned" only: it
  // then steps exactly as one given spectral_radius = 0.5, while "plain"
  // keeps its 0.8.
  fsi::insertOptions("-tuned_ts_alpha_radius 0.5");
  auto run = [](const std::string& name, double radius) {
    SolidParams p = oneDof(2, 0.0, 0.0);
    p.name = name;
    p.spectral_radius = radius;
    ElasticSolid s(p);
    std::vector<double> u(s.dofs(), 0.0), v(s.dofs(), 0.0);
    for (std::size_t node : s.mesh().groupNodes("xmax")) u[2 * node] = 1e-3;
    s.setState(u, v);
    for (int i = 0; i < 20; ++i) s.advance(0.1);
    return s.displacement();
  };
  const auto tuned = run("tuned", 0.8), half = run("plain", 0.5), plain = run("plain", 0.8);
  EXPECT_EQ(tuned, half);
  EXPECT_NE(tuned, plain);
}

TEST(ElasticSolid, SaveAndRestoreRepeatAStepBitForBit) {
  SolidParams p = cantilever2d(10, 1, MaterialParams::Model::StVenantKirchhoff);
  ElasticSolid s(p);
  s.setNodalForces(fsi::tractionLoads(s.mesh(), "xmax", {0, -200.0, 0}));
  for (int i = 0; i < 5; ++i) s.advance(1e-3);
  const auto saved = s.saveState();
  s.advance(1e-3);
  const auto first = s.displacement();
  s.restoreState(saved);
  EXPECT_EQ(s.time(), saved[1]);
  s.advance(1e-3);
  for (std::size_t i = 0; i < first.size(); ++i) ASSERT_EQ(first[i], s.displacement()[i]) << i;
}

// What a run asks of a solid between its steps changes none of them: its
// energies (the outputs), and a state saved on the way (a checkpoint or the
// run's last good state) between a save and the restore of an implicit
// step, bit for bit.
TEST(ElasticSolid, QueriesBetweenStepsChangeNothing) {
  SolidParams p = cantilever2d(10, 1, MaterialParams::Model::StVenantKirchhoff);
  auto run = [&](bool ask) {
    ElasticSolid s(p);
    s.setNodalForces(fsi::tractionLoads(s.mesh(), "xmax", {0, -200.0, 0}));
    for (int i = 0; i < 4; ++i) {
      s.advance(1e-3);
      if (ask) (void)s.kineticEnergy(), (void)s.strainEnergy();
    }
    const auto atStart = s.saveState();  // an implicit step's start
    s.advance(1e-3);
    if (ask) (void)s.saveState();  // a checkpoint taken in between
    s.restoreState(atStart);       // the step repeated
    s.advance(1e-3);
    if (ask) (void)s.kineticEnergy();
    s.advance(1e-3);
    return std::pair{s.displacement(), s.velocity()};
  };
  const auto plain = run(false), asked = run(true);
  for (std::size_t i = 0; i < plain.first.size(); ++i) {
    ASSERT_EQ(plain.first[i], asked.first[i]) << i;
    ASSERT_EQ(plain.second[i], asked.second[i]) << i;
  }
}

// A step whose Newton iterates turn an element inside out (a solid far too
// soft for its load: E given in MPa, say) fails as a diverged solve (a
// run's exit code 7, with its last good state), naming the solid, the
// time, the element and the likely cause; the solid is left as it was.
TEST(ElasticSolid, AnElementTurnedInsideOutIsADivergedStepNamingTheElement) {
  SolidParams p = cantilever2d(4, 1, MaterialParams::Model::NeoHookean);
  p.material.youngs_modulus = 10.0;  // meant: 10 MPa
  ElasticSolid s(p);
  s.setNodalForces(fsi::tractionLoads(s.mesh(), "xmax", {-2e3, -2e3, 0}));
  double before = 0.0;
  try {
    for (int i = 0; i < 200; ++i) {
      before = s.time();
      s.advance(2e-2);
    }
    FAIL() << "the steps did not fail";
  } catch (const fsi::Error& e) {
    EXPECT_EQ(e.kind(), fsi::Error::Kind::Diverged) << e.what();
    const std::string m = e.what();
    EXPECT_NE(m.find("solid 'beam': the step from t = "), std::string::npos) << m;
    EXPECT_NE(m.find("element "), std::string::npos) << m;
    EXPECT_NE(m.find("turned inside out"), std::string::npos) << m;
    EXPECT_NE(m.find("youngs_modulus = 10 Pa"), std::string::npos) << m;
  }
  EXPECT_EQ(s.time(), before);
}

// A checkpoint: a fresh solid (another process's, in a restart) given the
// saved state goes on bit for bit as the saved one does, because the state
// carries generalized-alpha's acceleration; restarting the integrator
// there instead (the state without it) gives other numbers.
TEST(ElasticSolid, AFreshSolidGivenASavedStateGoesOnBitForBit) {
  SolidParams p = cantilever2d(10, 1, MaterialParams::Model::StVenantKirchhoff);
  ElasticSolid a(p);
  const auto loads = fsi::tractionLoads(a.mesh(), "xmax", {0, -200.0, 0});
  a.setNodalForces(loads);
  for (int i = 0; i < 5; ++i) a.advance(1e-3);
  const auto saved = a.saveState();
  EXPECT_EQ(saved[2], 0.0);  // an acceleration to carry on from
  for (int i = 0; i < 3; ++i) a.advance(1e-3);
  ElasticSolid b(p);
  b.setNodalForces(loads);
  b.restoreState(saved);
  for (int i = 0; i < 3; ++i) b.advance(1e-3);
  for (std::size_t i = 0; i < a.dofs(); ++i) {
    ASSERT_EQ(a.displacement()[i], b.displacement()[i]) << i;
    ASSERT_EQ(a.velocity()[i], b.velocity()[i]) << i;
  }
  auto restarted = saved;
  restarted[2] = 1.0;  // "restart the integrator here"
  ElasticSolid c(p);
  c.setNodalForces(loads);
  c.restoreState(restarted);
  for (int i = 0; i < 3; ++i) c.advance(1e-3);
  bool differs = false;
  for (std::size_t i = 0; i < a.dofs(); ++i)
    differs = differs || a.velocity()[i] != c.velocity()[i];
  EXPECT_TRUE(differs);
}

TEST(ElasticSolid, BadParametersAreRejectedWithTheReason) {
  SolidParams p = cantilever2d(2, 1, MaterialParams::Model::Linear);
  p.material.poisson_ratio = 0.5;
  EXPECT_THROW(
      {
        try {
          ElasticSolid s(p);
        } catch (const fsi::Error& e) {
          EXPECT_NE(std::string(e.what()).find("poisson_ratio"), std::string::npos);
          throw;
        }
      },
      fsi::Error);
  p = cantilever2d(2, 1, MaterialParams::Model::Linear);
  p.constraints[0].group = "left";
  try {
    ElasticSolid s(p);
    FAIL();
  } catch (const fsi::Error& e) {
    EXPECT_NE(
        std::string(e.what()).find("'left' is not in the mesh (groups: xmax, xmin, ymax, ymin)"),
        std::string::npos)
        << e.what();
  }
}

}  // namespace
