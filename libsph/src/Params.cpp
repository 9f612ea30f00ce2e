#include <fmt/format.h>

#include <climits>
#include <cmath>
#include <sph/Error.hpp>
#include <sph/Params.hpp>
#include <string>

namespace sph {
namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw Error(what);
}
void checkBox(const Box& b, int dim, const std::string& where) {
  for (int d = 0; d < dim; ++d)
    require(std::isfinite(b.min[d]) && std::isfinite(b.max[d]) && b.min[d] < b.max[d],
            where + ": min must be below max in every coordinate");
}
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr Range kPositive{0.0, kInf, true, false};
constexpr Range kNonNegative{0.0, kInf, false, false};
constexpr Range kUnit{0.0, 1.0, false, false};

std::vector<double> one(double v) { return {v}; }
std::vector<double> opt(const std::optional<double>& v) {
  return v ? std::vector<double>{*v} : std::vector<double>{};
}
template <class T, class F>
std::vector<double> each(const std::vector<T>& items, F f) {
  std::vector<double> out;
  for (const T& x : items) f(x, out);
  return out;
}
}  // namespace

std::string Range::describe() const {
  if (hi == kInf) return fmt::format("{} {}", lo_open ? ">" : ">=", lo);
  return fmt::format("in {}{}, {}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
}

const std::vector<ParamRange>& paramRanges() {
  using P = const CaseParams&;
  static const std::vector<ParamRange> table{
      {"fluid.density", kPositive, [](P p) { return one(p.fluid.rho0); }},
      {"fluid.gamma", {1.0, kInf, true, false}, [](P p) { return one(p.fluid.gamma); }},
      {"fluid.sound_speed", kPositive, [](P p) { return opt(p.fluid.sound.c0); }},
      {"fluid.bulk_modulus", kPositive, [](P p) { return opt(p.fluid.sound.k0); }},
      {"fluid.max_velocity", kPositive, [](P p) { return opt(p.fluid.sound.max_velocity); }},
      {"fluid.viscosity", kNonNegative, [](P p) { return one(p.fluid.viscosity); }},
      {"fluid.q1", kNonNegative, [](P p) { return one(p.fluid.q1); }},
      {"fluid.q2", kNonNegative, [](P p) { return one(p.fluid.q2); }},
      {"fluid.boundary_viscosity", kUnit, [](P p) { return one(p.fluid.boundary_viscosity); }},
      {"numerics.spacing", kPositive, [](P p) { return one(p.numerics.spacing); }},
      {"numerics.h_factor", {1.0, 3.0, false, false}, [](P p) { return one(p.numerics.h_factor); }},
      {"numerics.cfl", {0.0, 1.0, true, false}, [](P p) { return one(p.numerics.cfl); }},
      {"numerics.max_dt", kNonNegative, [](P p) { return one(p.numerics.max_dt); }},
      {"numerics.shepard_every",
       {0.0, double(INT_MAX), false, false},
       [](P p) { return one(p.numerics.shepard_every); }},
      {"numerics.density_diffusion", kUnit, [](P p) { return one(p.numerics.density_diffusion); }},
      {"numerics.end_time", kPositive, [](P p) { return one(p.numerics.end_time); }},
      {"wall.layers",
       {1.0, 10.0, false, false},
       [](P p) {
         return each(p.walls, [](const WallSpec& w, auto& v) { v.push_back(w.layers); });
       }},
      {"gate.speed", kPositive,
       [](P p) {
         return each(p.gates, [](const GateSpec& g, auto& v) {
           if (g.motion == GateSpec::Motion::Lift) v.push_back(g.speed);
         });
       }},
      {"gate.start_time", kNonNegative,
       [](P p) {
         return each(p.gates, [](const GateSpec& g, auto& v) { v.push_back(g.start_time); });
       }},
      {"probe.min_height", kNonNegative,
       [](P p) {
         return each(p.probes, [](const ProbeSpec& q, auto& v) { v.push_back(q.min_height); });
       }},
      {"probe.radius", kNonNegative,
       [](P p) {
         return each(p.probes, [](const ProbeSpec& q, auto& v) {
           if (q.type == ProbeSpec::Type::WallPressure) v.push_back(q.radius);
         });
       }},
      {"output.frame_interval", kNonNegative, [](P p) { return one(p.output.frame_interval); }},
      {"output.probe_interval", kNonNegative, [](P p) { return one(p.output.probe_interval); }},
  };
  return table;
}

const Range& paramRange(std::string_view key) {
  for (const ParamRange& r : paramRanges())
    if (key == r.key) return r.range;
  throw Error(fmt::format("paramRange: no parameter '{}'", key));
}

void validate(const CaseParams& p) {
  require(p.dimension == 2 || p.dimension == 3, "case.dimension must be 2 or 3");
  for (const ParamRange& r : paramRanges())
    for (double v : r.values(p))
      require(r.range.contains(v),
              fmt::format("{} must be {}, got {}", r.key, r.range.describe(), v));
  const auto& f = p.fluid;
  const int given = int(f.sound.c0.has_value()) + int(f.sound.k0.has_value()) +
                    int(f.sound.max_velocity.has_value());
  require(given == 1, "fluid: give exactly one of sound_speed, bulk_modulus, max_velocity");
  for (const auto& b : p.fluid_blocks) checkBox(b.box, p.dimension, "fluid_block");
  for (const auto& w : p.walls) checkBox(w.box, p.dimension, "wall");
  for (const auto& g : p.gates) checkBox(g.box, p.dimension, "gate");
  if (p.domain) checkBox(*p.domain, p.dimension, "domain");
  for (std::size_t k = 0; k < p.probes.size(); ++k) {
    require(!p.probes[k].name.empty(), "probe: every probe needs a name");
    for (std::size_t j = 0; j < k; ++j)
      require(p.probes[j].name != p.probes[k].name,
              "probe: duplicate name '" + p.probes[k].name + "'");
  }
}

}  // namespace sph
