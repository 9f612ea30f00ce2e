/// \file RunChecks.cpp
/// The checks of each finished step: values that are not finite, fluid
/// lost through the domain, a dt that collapsed, a speed beyond c0/10. A
/// failure writes the last good state and stops the run.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>
#include <vector>

#include "DriverImpl.hpp"

namespace fsi::run {

namespace {

const char* kindName(std::int32_t k) {
  switch (static_cast<sph::Kind>(k)) {
    case sph::Kind::Fluid:
      return "fluid";
    case sph::Kind::Wall:
      return "wall";
    default:
      return "structure";
  }
}

template <std::size_t N>
std::string vec(const std::array<double, N>& x, int n = static_cast<int>(N)) {
  std::string s = "(";
  for (int d = 0; d < n; ++d) s += fmt::format("{}{:.6g}", d ? ", " : "", x[d]);
  return s + ")";
}

}  // namespace

template <int D>
std::string DriverD<D>::departedWhere(const sph::LostParticle& p) const {
  if (p.face >= 6) return fmt::format("from {} m (its position was not finite)", vec(p.x, D));
  // The wall whose surface is nearest to where it left.
  const sph::CaseParams& c = case_.fluid;
  double best = std::numeric_limits<double>::infinity();
  std::string near;
  for (std::size_t k = 0; k < c.walls.size(); ++k) {
    const sph::Box& b = c.walls[k].box;
    double out = 0.0, in = std::numeric_limits<double>::infinity();
    for (int d = 0; d < D; ++d) {
      const double e = std::max(b.min[d] - p.x[d], p.x[d] - b.max[d]);
      if (e > 0.0) out += e * e;
      in = std::min(in, -e);
    }
    const double dist = out > 0.0 ? std::sqrt(out) : in;
    if (dist < best) {
      best = dist;
      std::string lo, hi;
      for (int d = 0; d < D; ++d) {
        lo += fmt::format("{}{:g}", d ? ", " : "", b.min[d]);
        hi += fmt::format("{}{:g}", d ? ", " : "", b.max[d]);
      }
      near = fmt::format("; the nearest wall is wall[{}] ({}, [{}] to [{}]), {:.3g} m from there",
                         k, c.walls[k].shape == sph::WallSpec::Shape::Tank ? "a tank" : "a block",
                         lo, hi, dist);
    }
  }
  return fmt::format("through the domain's {} face at {} m{}", sph::departureFaceName(p.face),
                     vec(p.x, D), near);
}

template <int D>
std::string DriverD<D>::cause(double vmax) const {
  const double c0 = sim().eos().c0();
  if (vmax > 0.1 * c0)
    return fmt::format(
        "likely cause: c0 = {:.4g} m/s is below 10 x the observed v_max = {:.4g} m/s (the "
        "weakly compressible assumption fails): raise fluid.sound_speed (or max_velocity)",
        c0, vmax);
  return std::string(
      "likely cause: the step is too long for the flow: lower numerics.cfl, or refine "
      "numerics.spacing");
}

template <int D>
void DriverD<D>::fail(int code, const std::string& what) {
  std::string saved;
  if (!opt_.output.empty()) {
    try {
      const std::filesystem::path p = writeBag(good_);
      saved = fmt::format(
          "\nthe last good state (step {}, t = {:.6g} s) is in {}; after changing the case, "
          "continue with: sphfsi restart {} --case CASE.toml",
          good_.int1("case/step"), good_.real1("case/time"), p.string(), p.string());
    } catch (const std::exception& e) {
      saved = fmt::format("\nno checkpoint of the last good state could be written: {}", e.what());
    }
  }
  throw RunFailure(code, what + saved);
}

template <int D>
void DriverD<D>::check() {
  const sph::Simulation<D>& s = sim();
  const auto& P = s.particles();
  const std::size_t n = P.size();
  const double c0 = s.eos().c0();
  const RunSpec& run = case_.run;
  std::size_t bad = n;
  double v2max = 0.0;
  // Raw arrays and no branch, so that the loop vectorises (it runs every
  // step). x - x is zero for a finite x and NaN for an infinite or NaN one.
  const double* __restrict prho = P.rho.data();
  const std::int32_t* __restrict pkind = P.kind.data();
  const double *x0 = P.x[0].data(), *x1 = P.x[1].data(), *x2 = P.x[D - 1].data();
  const double *v0 = P.v[0].data(), *v1 = P.v[1].data(), *v2p = P.v[D - 1].data();
  constexpr auto fluidKind = static_cast<std::int32_t>(sph::Kind::Fluid);
#pragma omp parallel for simd reduction(min : bad) reduction(max : v2max) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    double z =
        (prho[i] - prho[i]) + (x0[i] - x0[i]) + (x1[i] - x1[i]) + (v0[i] - v0[i]) + (v1[i] - v1[i]);
    double v2 = 0.0;
    v2 += v0[i] * v0[i];
    v2 += v1[i] * v1[i];
    if constexpr (D == 3) {
      z += (x2[i] - x2[i]) + (v2p[i] - v2p[i]);
      v2 += v2p[i] * v2p[i];
    }
    const std::size_t b = z == 0.0 ? n : i;
    bad = b < bad ? b : bad;
    const double f = pkind[i] == fluidKind ? v2 : 0.0;
    v2max = f > v2max ? f : v2max;
  }
  const double maxSpeed = std::sqrt(v2max);
  const std::string where = fmt::format("at step {}, t = {:.6g} s", s.steps(), s.time());
  // A particle whose position became NaN leaves the grid: it is removed
  // as lost in the step, and caught here by its record.
  const sph::LostParticle& lost = s.lastLost();
  bool lostFinite = true;
  for (int d = 0; d < D; ++d)
    lostFinite = lostFinite && std::isfinite(lost.x[d]) && std::isfinite(lost.v[d]);
  if (bad < n || (lost.id >= 0 && lost.t == s.time() && !lostFinite)) {
    std::array<double, D> x{}, v{};
    std::int64_t id = lost.id;
    std::int32_t kind = lost.kind;
    double rho = std::numeric_limits<double>::quiet_NaN();
    if (bad < n) {
      for (int d = 0; d < D; ++d) x[d] = P.x[d][bad], v[d] = P.v[d][bad];
      id = P.id[bad];
      kind = P.kind[bad];
      rho = P.rho[bad];
    } else {
      for (int d = 0; d < D; ++d) x[d] = lost.x[d], v[d] = lost.v[d];
    }
    fail(kNonFiniteExit,
         fmt::format("a value is not finite {}: {} particle id {} at {} m, velocity {} m/s, "
                     "density {:.6g} kg/m^3; {}",
                     where, kindName(kind), id, vec(x), vec(v), rho,
                     cause(good_.real1("run/max_speed"))));
  }
  for (std::size_t k = 0; k < coupler_.structureCount(); ++k) {
    const BodyLoads& L = coupler_.loads(k);
    bool ok = true;
    for (int d = 0; d < 3; ++d) ok = ok && std::isfinite(L.force[d]) && std::isfinite(L.moment[d]);
    if (k < coupler_.bodyCount()) {
      const RigidBody& b = coupler_.body(k);
      for (int d = 0; d < 3; ++d)
        ok = ok && std::isfinite(b.position()[d]) && std::isfinite(b.velocity()[d]);
    } else if (k < coupler_.bodyCount() + coupler_.solidCount()) {
      const auto& u = coupler_.solid(k - coupler_.bodyCount()).solid().displacement();
      const auto it = std::find_if(u.begin(), u.end(), [](double x) { return !std::isfinite(x); });
      if (ok && it != u.end())
        fail(kNonFiniteExit, fmt::format("a value is not finite {}: solid '{}' node {} (0-based) "
                                         "has displacement {} ; {}",
                                         where, coupler_.structure(k).name(), (it - u.begin()) / D,
                                         *it, cause(maxSpeed)));
    }
    if (!ok)
      fail(kNonFiniteExit,
           fmt::format("a value is not finite {}: structure '{}' (its loads or motion); {}", where,
                       coupler_.structure(k).name(), cause(maxSpeed)));
  }
  const sph::Departures& dep = s.departures();
  if (dep.lost_structure > 0) {
    // Never a silent removal: the structure would lose a piece of its
    // surface, and its loads with it.
    const sph::LostParticle& p = dep.last_structure;
    const std::size_t k = static_cast<std::size_t>(p.group);
    fail(kLostExit,
         fmt::format("an interface particle of '{}' (id {}) left the domain {} {}, velocity {} "
                     "m/s. The structure's motion must stay inside [domain]: enlarge it (the "
                     "structure would otherwise lose part of its wetted surface and its loads)",
                     k < coupler_.structureCount() ? coupler_.structure(k).name() : "?", p.id,
                     where, departedWhere(p), vec(p.v, D)));
  }
  const double lostFraction =
      static_cast<double>(s.lostFluid()) / static_cast<double>(std::max<std::int64_t>(fluid0_, 1));
  if (lostFraction > run.max_lost_fraction)
    fail(kLostExit,
         fmt::format("{} fluid particles ({:.3g} % of {}) have left the domain {}{}, more than "
                     "run.max_lost_fraction = {:g}; the last, id {}, left {} with velocity {} m/s "
                     "at t = {:.6g} s. Where the case lets water leave (an open end, the end of a "
                     "floor), name that face in [domain] outflow; otherwise the domain may not "
                     "hold the flow, or the flow blew up; {}",
                     s.lostFluid(), 100.0 * lostFraction, fluid0_, where, lostFaces(),
                     run.max_lost_fraction, lost.id, departedWhere(lost), vec(lost.v, D), lost.t,
                     cause(maxSpeed)));
  const double dt = s.nextDt();
  const sph::DtLimits& L = s.dtLimits();
  if (!(dt >= run.min_dt_ratio * dt0_) && !(s.time() >= endTime())) {
    // The particle the limit comes from.
    std::string who;
    std::size_t worst = n;
    double top = -1.0;
    const bool force = std::string_view(L.limiting()) == "force";
    for (std::size_t i = 0; i < n; ++i) {
      if (!P.isFluid(i)) continue;
      double q = 0.0;
      for (int d = 0; d < D; ++d) q += force ? P.a[d][i] * P.a[d][i] : P.v[d][i] * P.v[d][i];
      if (q > top) top = q, worst = i;
    }
    if (worst < n) {
      std::array<double, D> x{};
      for (int d = 0; d < D; ++d) x[d] = P.x[d][worst];
      who =
          fmt::format("; fluid particle id {} at {} m has the largest {} ({:.4g} {})", P.id[worst],
                      vec(x), force ? "|a|" : "speed", std::sqrt(top), force ? "m/s^2" : "m/s");
    }
    fail(kDtExit,
         fmt::format("dt collapsed {}: the next dt {:.4g} s is below run.min_dt_ratio = {:g} of "
                     "the first step's {:.4g} s, limited by {} (sound {:.3g}, force {:.3g}, "
                     "viscous {:.3g}){}; {}",
                     where, dt, run.min_dt_ratio, dt0_, L.limiting(), L.sound, L.force, L.viscous,
                     who, cause(maxSpeed)));
  }
  if (!warnedSpeed_ && maxSpeed > 0.1 * c0 && s.steps() % kGuardEvery == 0) {
    // (Every kGuardEvery steps: a splash may keep the fastest particle
    // above c0/10 for long.) The flow's speed, not one spray particle's: the speed that 0.1 % of
    // the fluid particles exceed (a WCSPH splash flings single particles
    // at about c0/10 whatever c0 is: its acoustic noise, not the flow).
    std::vector<double> speeds;
    for (std::size_t i = 0; i < n; ++i) {
      if (!P.isFluid(i)) continue;
      double v2 = 0.0;
      for (int d = 0; d < D; ++d) v2 += P.v[d][i] * P.v[d][i];
      speeds.push_back(v2);
    }
    const std::size_t k = speeds.size() - 1 - speeds.size() / 1000;
    std::nth_element(speeds.begin(), speeds.begin() + static_cast<long>(k), speeds.end());
    const double flow = std::sqrt(speeds[k]);
    if (flow > 0.1 * c0) {
      warnedSpeed_ = true;
      say(fmt::format(
          "warning   {}: the fluid's speed exceeds c0/10 = {:.4g} m/s (0.1 % of its particles "
          "are faster than {:.4g} m/s, the fastest {:.4g} m/s); density errors grow as "
          "(v/c0)^2 beyond 1 %: raise fluid.sound_speed (c0 >= 10 v_max)",
          where, 0.1 * c0, flow, maxSpeed));
    }
  }
}

// The members defined here (the class itself is instantiated in Driver.cpp).
template std::string DriverD<2>::departedWhere(const sph::LostParticle&) const;
template std::string DriverD<3>::departedWhere(const sph::LostParticle&) const;
template std::string DriverD<2>::cause(double) const;
template std::string DriverD<3>::cause(double) const;
template void DriverD<2>::fail(int, const std::string&);
template void DriverD<3>::fail(int, const std::string&);
template void DriverD<2>::check();
template void DriverD<3>::check();

}  // namespace fsi::run
