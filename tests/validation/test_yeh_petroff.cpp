// Dam-break bore on a square column (3D): the force on the column against
// the Yeh-Petroff experiment, at a resolution CI affords (dp = 2 cm).
//
// The metric is the (data/validation/yeh_petroff/README.md): one
// alignment on the time the force first exceeds 5 N, both series smoothed
// over 0.04 s. At dp = 2 cm the 1 cm wet bed becomes one 2 cm layer and the
// column is 6 particles wide: the impact peak is about twice too high there
// (still 37 % too high at 1 cm, README), so this test checks what the
// coarse run does resolve: the plateau and the timing of the negative load
// from the reflected wave.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fsi/Coupler.hpp>
#include <functional>

#include "support/CaseRun.hpp"

namespace {

struct Series {
  std::vector<double> t, f;
};

Series sorted(const sphtest::Table& tab) {
  std::vector<std::pair<double, double>> p;
  for (std::size_t k = 0; k < tab.cols[0].size(); ++k)
    p.emplace_back(tab.cols[0][k], tab.cols[1][k]);
  std::sort(p.begin(), p.end());
  Series s;
  for (auto [t, f] : p) s.t.push_back(t), s.f.push_back(f);
  return s;
}

/// Centred moving average over `w` seconds.
Series smooth(const Series& s, double w) {
  Series o{s.t, {}};
  for (double t : s.t) {
    double sum = 0, n = 0;
    for (std::size_t k = 0; k < s.t.size(); ++k)
      if (std::abs(s.t[k] - t) <= 0.5 * w) sum += s.f[k], n += 1;
    o.f.push_back(sum / n);
  }
  return o;
}

double firstAbove(const Series& s, double level) {
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (s.f[k] > level) return s.t[k];
  return NAN;
}

struct Metrics {
  double peak = -INFINITY, plateau = 0, fmin = INFINITY, tmin = 0;
};

Metrics metrics(const Series& s) {
  Metrics m;
  double n = 0;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    const double t = s.t[k], f = s.f[k];
    if (t <= 2.0) m.peak = std::max(m.peak, f);
    if (t >= 0.55 && t <= 0.9) m.plateau += f, n += 1;
    if (t >= 1.0 && t <= 2.0 && f < m.fmin) m.fmin = f, m.tmin = t;
  }
  m.plateau /= n;
  return m;
}

/// The shipped case at dp = 2 cm with `boundary`, `adjust` applied to its
/// parameters, run to `end`: 5 ms averages of the streamwise load, as in
/// loads/column.csv.
Series runCoarse(sph::BoundaryType boundary, double end,
                 const std::function<void(sph::CaseParams&)>& adjust = {}) {
  auto c = sphfsi::app::loadFullCase(sphtest::sourcePath("data/cases/yeh_petroff3d.toml"));
  c.fluid.numerics.spacing = 0.02;  // CI resolution
  c.fluid.numerics.boundary = boundary;
  if (adjust) adjust(c.fluid);
  c.fluid.output.probe_interval = 0.005;
  sph::validate(c.fluid);
  EXPECT_EQ(c.bodies.at(0).name, "column");
  fsi::Coupler<3> coupler(c.fluid, c.bodies);
  Series sim;
  fsi::LoadsAverage avg;
  double next = 0.005;
  while (coupler.time() < end) {
    const double dt = coupler.fluid().nextDt();
    coupler.step();
    avg.add(coupler.loads(0), dt);
    if (coupler.time() < next) continue;
    next += 0.005;
    sim.t.push_back(coupler.time() - 0.5 * avg.span());
    sim.f.push_back(avg.mean().force[0]);
    avg.reset();
  }
  return sim;
}

Series experiment() {
  return sorted(sphtest::readCsv(sphtest::sourcePath(
      "data/validation/yeh_petroff/yeh_petroff_force_raad_bidoae_fig18_pysph.csv")));
}

TEST(YehPetroff, ColumnForceAtCoarseResolution) {
  const Series sim = runCoarse(sph::BoundaryType::Dynamic, 2.0);
  const Series exp = experiment();
  const Series es = smooth(exp, 0.04);
  Series ss = smooth(sim, 0.04);
  const double shift = firstAbove(es, 5.0) - firstAbove(ss, 5.0);
  for (double& t : ss.t) t += shift;
  const Metrics m = metrics(ss), e = metrics(es);
  double sq = 0, n = 0;
  for (std::size_t k = 0; k < exp.t.size(); ++k) {
    if (exp.t[k] < 0.0 || exp.t[k] > 2.0) continue;
    const double d = sphtest::interpolate(ss.t, ss.f, exp.t[k]) - exp.f[k];
    if (std::isfinite(d)) sq += d * d, n += 1;
  }
  const double rms = std::sqrt(sq / n);
  std::printf(
      "Yeh-Petroff (dp = 2 cm): shift %+.3f s; peak %.1f N (exp. %.1f); plateau %.1f N "
      "(exp. %.1f, %+.0f %%); minimum %.1f N at %.2f s (exp. %.1f N at %.2f s); RMS %.1f N "
      "(%.0f %% of the peak)\n",
      shift, m.peak, e.peak, m.plateau, e.plateau, 100 * (m.plateau / e.plateau - 1), m.fmin,
      m.tmin, e.fmin, e.tmin, rms, 100 * rms / e.peak);
  EXPECT_LT(std::abs(shift), 0.3);  // the bore arrives on time
  // The issue bounds the plateau at 15 % for the full run (README); the
  // coarse run sits at +11 to +14 %, so it is held to 20 % here.
  EXPECT_NEAR(m.plateau, e.plateau, 0.20 * e.plateau);
  EXPECT_NEAR(m.tmin, e.tmin, 0.1);  // the 0.1 s
  EXPECT_LT(m.fmin, 0.0);            // the load turns negative
  EXPECT_GT(m.peak, e.peak);         // the impact is not missed
}

// The impact with the modified dynamic boundary (README, Validation): the
// dynamic boundary's cushion in front of the face is gone and the smoothed
// peak drops from 58.4 N to 36.2 N at this resolution (+20 % on the
// experiment's 30.1 N; +2 % at dp = 1.5 cm). The first 0.6 s hold the
// impact. Held to 25 % above (the coarse bed layer is 2 cm, twice the
// experiment's) and to no less than the experiment's (the impact is met).
TEST(YehPetroff, ImpactPeakWithMdbcAtCoarseResolution) {
  const Series sim = runCoarse(sph::BoundaryType::Modified, 0.6);
  const Series es = smooth(experiment(), 0.04);
  const Series ss = smooth(sim, 0.04);
  const double peak = *std::max_element(ss.f.begin(), ss.f.end());
  const double epeak = metrics(es).peak;
  std::printf("Yeh-Petroff (dp = 2 cm, mDBC): peak %.1f N (exp. %.1f, %+.0f %%)\n", peak, epeak,
              100 * (peak / epeak - 1));
  EXPECT_LT(peak, 1.25 * epeak);
  EXPECT_GT(peak, epeak);
}

// mDBC with the mirrored ghost velocity in the continuity equation
// (mdbc_slip = "mirror") and the linear artificial viscosity at q2 = 0.1 (README,
// Validation): the plateau that plain mDBC leaves 31 % low at this
// resolution (11.4 N with q2 = 0.1 alone) comes to -5 %, and the peak to
// +12 %. Held to the bounds for the full run, 15 % and 20 %; the
// first 0.95 s hold the impact and the plateau.
TEST(YehPetroff, PlateauWithMdbcSlipAtCoarseResolution) {
  const Series sim = runCoarse(sph::BoundaryType::Modified, 0.95, [](sph::CaseParams& p) {
    p.numerics.mdbc_slip = sph::SlipMode::Mirror;
    p.fluid.q2 = 0.1;
  });
  const Series es = smooth(experiment(), 0.04);
  Series ss = smooth(sim, 0.04);
  const double shift = firstAbove(es, 5.0) - firstAbove(ss, 5.0);
  for (double& t : ss.t) t += shift;
  const Metrics m = metrics(ss), e = metrics(es);  // the run ends before the minimum's window
  const double peak = m.peak, plateau = m.plateau;
  std::printf(
      "Yeh-Petroff (dp = 2 cm, mDBC, mdbc_slip = mirror, q2 = 0.1): shift %+.3f s; peak %.1f N "
      "(exp. "
      "%.1f, %+.0f %%); plateau %.1f N (exp. %.1f, %+.0f %%)\n",
      shift, peak, e.peak, 100 * (peak / e.peak - 1), plateau, e.plateau,
      100 * (plateau / e.plateau - 1));
  EXPECT_LT(std::abs(shift), 0.3);  // the bore arrives on time
  EXPECT_NEAR(plateau, e.plateau, 0.15 * e.plateau);
  EXPECT_NEAR(peak, e.peak, 0.20 * e.peak);
}

}  // namespace
