#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <sph/Error.hpp>
#include <sph/Geometry.hpp>
#include <sph/Kernel.hpp>
#include <sph/Probes.hpp>

namespace sph {
namespace {

template <int D>
std::array<double, D> positionOf(const Particles<D>& P, std::size_t i) {
  std::array<double, D> p;
  for (int d = 0; d < D; ++d) p[d] = P.x[d][i];
  return p;
}

template <int D>
bool connected(const Simulation<D>& sim, std::size_t i) {
  const auto& P = sim.particles();
  const double dp = sim.params().numerics.spacing;
  const double r2max = 2.25 * dp * dp;
  const auto pi = positionOf<D>(P, i);
  int count = 0;
  sim.grid().forEachCandidate(pi, 1.5 * dp, [&](std::uint32_t j) {
    if (j == i || !P.isFluid(j)) return;
    double r2 = 0.0;
    for (int d = 0; d < D; ++d) r2 += (P.x[d][j] - pi[d]) * (P.x[d][j] - pi[d]);
    if (r2 < r2max) ++count;
  });
  return count >= kConnectedNeighbours;
}

/// Among fluid particles accepted by `select`, the connected one with the
/// largest key; returns its key or NaN.
template <int D, class Select, class Key>
double topConnected(const Simulation<D>& sim, Select select, Key key) {
  const auto& P = sim.particles();
  std::vector<std::uint32_t> cand;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.isFluid(i) && select(i)) cand.push_back(static_cast<std::uint32_t>(i));
  // Largest key first; ties broken by id so the result is reproducible.
  std::sort(cand.begin(), cand.end(), [&](std::uint32_t a, std::uint32_t b) {
    const double ka = key(a), kb = key(b);
    return ka != kb ? ka > kb : P.id[a] < P.id[b];
  });
  for (std::uint32_t i : cand)
    if (connected<D>(sim, i)) return key(i);
  return std::numeric_limits<double>::quiet_NaN();
}

/// Shepard-normalised SPH interpolation at x of the N values value(j) of
/// the fluid particles: sum_j V_j W_j value(j) / sum_j V_j W_j; NaN if no
/// fluid particle lies within 2h.
template <int D, std::size_t N, class Value>
std::array<double, N> interpolateFluid(const Simulation<D>& sim, const std::array<double, D>& x,
                                       Value value) {
  const auto& P = sim.particles();
  const double h = sim.h();
  const double supp2 = 4.0 * h * h;
  std::array<double, N> num{};
  double den = 0.0;
  auto accumulate = [&](const auto& kern) {
    sim.grid().forEachCandidate(x, 2.0 * h, [&](std::uint32_t j) {
      if (!P.isFluid(j)) return;
      double r2 = 0.0;
      for (int d = 0; d < D; ++d) r2 += (P.x[d][j] - x[d]) * (P.x[d][j] - x[d]);
      if (r2 >= supp2) return;
      const double w = kern.W(std::sqrt(r2)) * P.mass[j] / P.rho[j];
      const std::array<double, N> v = value(j);
      for (std::size_t k = 0; k < N; ++k) num[k] += w * v[k];
      den += w;
    });
  };
  if (sim.params().numerics.kernel == KernelType::CubicSpline)
    accumulate(CubicSpline<D>(h));
  else
    accumulate(WendlandC2<D>(h));
  for (double& v : num) v = den > 0.0 ? v / den : std::numeric_limits<double>::quiet_NaN();
  return num;
}

template <int D>
std::array<double, D> pointOf(const ProbeSpec& pr) {
  std::array<double, D> x;
  for (int d = 0; d < D; ++d) x[d] = pr.position[d];
  return x;
}

/// The normal stress the fluid puts on a wall face at the probe: the
/// pressure part of the fluid's pair forces (eq. 5) on the wall particles
/// behind a patch of the face (within `radius` of the probe along the face,
/// through all the wall's layers), their normal component summed and
/// divided by the patch's area (its first-layer particles times
/// dp^(D-1)). NaN when the probe is on no face. This is what the wall
/// carries there, whatever the boundary model keeps between the water and
/// the wall: the pair forces are the momentum the two exchange.
template <int D>
double wallPressure(const Simulation<D>& sim, const ProbeSpec& pr) {
  const CaseParams& prm = sim.params();
  const double dp = prm.numerics.spacing, h = sim.h();
  const auto face = wallFaceAt(prm, pr.position, dp);
  if (!face) return std::numeric_limits<double>::quiet_NaN();
  const double r = pr.radius > 0.0 ? pr.radius : dp;
  const double depth = prm.walls[face->wall].layers * dp;
  const auto& P = sim.particles();
  const auto& eos = sim.eos();
  auto prho2 = [&](std::uint32_t j) { return eos.pressure(P.rho[j]) / (P.rho[j] * P.rho[j]); };
  double normalForce = 0.0;
  std::size_t firstLayer = 0;
  auto sum = [&](const auto& kern) {
    const double reach = std::sqrt(r * r + depth * depth) + dp;
    sim.grid().forEachCandidate(pointOf<D>(pr), reach, [&](std::uint32_t b) {
      if (P.kind[b] != static_cast<std::int32_t>(Kind::Wall) || P.group[b] >= 0) return;  // gates
      std::array<double, 3> xb{};
      for (int d = 0; d < D; ++d) xb[d] = P.x[d][b];
      const double s = face->distance(xb);  // negative: behind the face
      if (s >= 0.0 || s <= -depth) return;
      double t2 = 0.0;
      for (int d = 0; d < D; ++d)
        if (d != face->axis) t2 += (xb[d] - pr.position[d]) * (xb[d] - pr.position[d]);
      if (t2 > r * r * (1.0 + 1e-12)) return;
      // The patch's area: its first-layer particles on the face. Particles
      // behind the face beyond its edge (a tank's corner block) carry part
      // of the face's normal load too and count for the force only.
      if (s > -dp && face->spans(xb, D, 0.0)) ++firstLayer;
      const double pb = prho2(b);
      double f = 0.0;  // the normal component of the force on b
      sim.grid().forEachCandidate(positionOf<D>(P, b), 2.0 * h, [&](std::uint32_t j) {
        if (!P.isFluid(j)) return;
        double dx[D], r2 = 0.0;
        for (int d = 0; d < D; ++d) {
          dx[d] = P.x[d][b] - P.x[d][j];
          r2 += dx[d] * dx[d];
        }
        if (r2 >= 4.0 * h * h || r2 == 0.0) return;
        f -= P.mass[j] * (pb + prho2(j)) * kern.F(std::sqrt(r2)) * dx[face->axis];
      });
      normalForce += P.mass[b] * f * face->normal;
    });
  };
  if (prm.numerics.kernel == KernelType::CubicSpline)
    sum(CubicSpline<D>(h));
  else
    sum(WendlandC2<D>(h));
  if (firstLayer == 0) return std::numeric_limits<double>::quiet_NaN();
  // The fluid pushes the wall away from itself, against the face normal.
  return -normalForce / (static_cast<double>(firstLayer) * std::pow(dp, D - 1));
}

}  // namespace

std::vector<std::string> probeColumns(const CaseParams& params) {
  static const char* const axes[] = {"_vx", "_vy", "_vz"};
  std::vector<std::string> names;
  for (const auto& pr : params.probes) {
    if (pr.type != ProbeSpec::Type::Velocity) {
      names.push_back(pr.name);
      continue;
    }
    for (int d = 0; d < params.dimension; ++d) {
      std::string col = pr.name;  // (append: operator+ trips g++ 12's -Wrestrict)
      col.append(axes[d]);
      names.push_back(std::move(col));
    }
  }
  return names;
}

bool isSensor(const ProbeSpec& probe) {
  return probe.type == ProbeSpec::Type::Pressure || probe.type == ProbeSpec::Type::WallPressure;
}

template <int D>
double evaluateSensor(const Simulation<D>& sim, const ProbeSpec& pr) {
  if (pr.type == ProbeSpec::Type::WallPressure) return wallPressure<D>(sim, pr);
  const auto& P = sim.particles();
  return interpolateFluid<D, 1>(sim, pointOf<D>(pr), [&](std::uint32_t j) {
    return std::array<double, 1>{sim.eos().pressure(P.rho[j])};
  })[0];
}

double SensorSeries::filter(double x, double dt) {
  if (std::isnan(x)) {
    primed_ = false;
    return x;
  }
  if (cutoff_ > 0.0 && primed_) {
    const double tau = 1.0 / (2.0 * std::numbers::pi * cutoff_);
    y_ += -std::expm1(-dt / tau) * (x - y_);
  } else {
    y_ = x;
  }
  primed_ = true;
  return y_;
}

double SensorSeries::seed(double x) { return filter(x, 0.0); }

void SensorSeries::add(double x, double dt) {
  const double y = filter(x, dt);
  span_ += dt;
  if (std::isnan(y)) return;
  sum_ += y * dt;
  weight_ += dt;
  max_ = any_ ? std::max(max_, y) : y;
  any_ = true;
}

double SensorSeries::mean() const {
  return any_ && weight_ > 0.0 ? sum_ / weight_ : std::numeric_limits<double>::quiet_NaN();
}

double SensorSeries::max() const { return any_ ? max_ : std::numeric_limits<double>::quiet_NaN(); }

void SensorSeries::reset() {
  sum_ = weight_ = span_ = max_ = 0.0;
  any_ = false;
}

std::vector<double> SensorSeries::state() const {
  return {y_, primed_ ? 1.0 : 0.0, sum_, weight_, span_, max_, any_ ? 1.0 : 0.0};
}

void SensorSeries::setState(const std::vector<double>& s) {
  if (s.size() != 7) throw Error("a sensor's state needs 7 numbers");
  y_ = s[0];
  primed_ = s[1] != 0.0;
  sum_ = s[2];
  weight_ = s[3];
  span_ = s[4];
  max_ = s[5];
  any_ = s[6] != 0.0;
}

template <int D>
std::vector<double> evaluateProbes(const Simulation<D>& sim) {
  const auto& P = sim.particles();
  const double dp = sim.params().numerics.spacing;
  std::vector<double> out;
  for (const auto& pr : sim.params().probes) {
    switch (pr.type) {
      case ProbeSpec::Type::Pressure:
        out.push_back(evaluateSensor<D>(sim, pr));
        break;
      case ProbeSpec::Type::Velocity: {
        const auto v = interpolateFluid<D, D>(sim, pointOf<D>(pr), [&](std::uint32_t j) {
          std::array<double, D> u;
          for (int d = 0; d < D; ++d) u[d] = P.v[d][j];
          return u;
        });
        out.insert(out.end(), v.begin(), v.end());
        break;
      }
      case ProbeSpec::Type::SurfaceHeight: {
        auto select = [&](std::size_t i) {
          for (int d = 0; d < D - 1; ++d)
            if (std::abs(P.x[d][i] - pr.position[d]) > 0.5 * dp) return false;
          return true;
        };
        auto key = [&](std::size_t i) { return P.x[D - 1][i]; };
        out.push_back(topConnected<D>(sim, select, key) + 0.5 * dp);
        break;
      }
      case ProbeSpec::Type::WallPressure:
        out.push_back(wallPressure<D>(sim, pr));
        break;
      case ProbeSpec::Type::Front: {
        auto select = [&](std::size_t i) { return P.x[D - 1][i] > pr.min_height; };
        auto key = [&](std::size_t i) { return P.x[0][i]; };
        out.push_back(topConnected<D>(sim, select, key) + 0.5 * dp);
        break;
      }
    }
  }
  return out;
}

template std::vector<double> evaluateProbes<2>(const Simulation<2>&);
template std::vector<double> evaluateProbes<3>(const Simulation<3>&);
template double evaluateSensor<2>(const Simulation<2>&, const ProbeSpec&);
template double evaluateSensor<3>(const Simulation<3>&, const ProbeSpec&);

}  // namespace sph
