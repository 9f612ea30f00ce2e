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
      {"fluid.density", kPositive, [](P p) { return one(p.fluid.rho0); },
       "the rest density rho0 is a mass per volume"},
      {"fluid.gamma",
       {1.0, kInf, true, false},
       [](P p) { return one(p.fluid.gamma); },
       "Murnaghan's exponent: above 1 the pressure stiffens under compression (7 for water)"},
      {"fluid.sound_speed", kPositive, [](P p) { return opt(p.fluid.sound.c0); },
       "c0 sets k0 = rho0 c0^2 / gamma and the step; the method needs c0 >= 10 v_max"},
      {"fluid.bulk_modulus", kPositive, [](P p) { return opt(p.fluid.sound.k0); },
       "k0 = rho0 c0^2 / gamma, a stiffness"},
      {"fluid.max_velocity", kPositive, [](P p) { return opt(p.fluid.sound.max_velocity); },
       "the flow's largest expected speed: c0 = 10 max_velocity"},
      {"fluid.viscosity", kNonNegative, [](P p) { return one(p.fluid.viscosity); },
       "a negative viscosity would feed the flow energy"},
      {"fluid.q1", kNonNegative, [](P p) { return one(p.fluid.q1); },
       "artificial viscosity dissipates; a negative Q1 would feed the flow energy"},
      {"fluid.q2", kNonNegative, [](P p) { return one(p.fluid.q2); },
       "artificial viscosity dissipates; a negative Q2 would feed the flow energy"},
      {"fluid.boundary_viscosity", kUnit, [](P p) { return one(p.fluid.boundary_viscosity); },
       "a fraction of the artificial viscosity between fluid and boundary"},
      {"numerics.spacing", kPositive, [](P p) { return one(p.numerics.spacing); },
       "the particle spacing dp sets h = h_factor dp, which must be positive"},
      {"numerics.h_factor",
       {1.0, 3.0, false, false},
       [](P p) { return one(p.numerics.h_factor); },
       "h = h_factor dp: below 1 a particle has too few neighbours, above 3 the support holds "
       "hundreds"},
      {"numerics.cfl",
       {0.0, 1.0, true, false},
       [](P p) { return one(p.numerics.cfl); },
       "the Courant number: above 1 the explicit step is unstable"},
      {"numerics.max_dt", kNonNegative, [](P p) { return one(p.numerics.max_dt); },
       "a cap on dt (0: none)"},
      {"numerics.shepard_every",
       {0.0, double(INT_MAX), false, false},
       [](P p) { return one(p.numerics.shepard_every); },
       "steps between Shepard filters (0: off)"},
      {"numerics.density_diffusion", kUnit, [](P p) { return one(p.numerics.density_diffusion); },
       "the diffusion coefficient delta (0.1 recommended)"},
      {"numerics.end_time", kPositive, [](P p) { return one(p.numerics.end_time); },
       "the run must last some time"},
      {"wall.layers",
       {1.0, 10.0, false, false},
       [](P p) { return each(p.walls, [](const WallSpec& w, auto& v) { v.push_back(w.layers); }); },
       "boundary particle layers: at least 1 (3 cover the kernel support 2h = 2.6 dp)"},
      {"gate.speed", kPositive,
       [](P p) {
         return each(p.gates, [](const GateSpec& g, auto& v) {
           if (g.motion == GateSpec::Motion::Lift) v.push_back(g.speed);
         });
       },
       "a lifting gate moves"},
      {"gate.start_time", kNonNegative,
       [](P p) {
         return each(p.gates, [](const GateSpec& g, auto& v) { v.push_back(g.start_time); });
       },
       "a time of the run"},
      {"probe.min_height", kNonNegative,
       [](P p) {
         return each(p.probes, [](const ProbeSpec& q, auto& v) { v.push_back(q.min_height); });
       },
       "a height of fluid"},
      {"probe.radius", kNonNegative,
       [](P p) {
         return each(p.probes, [](const ProbeSpec& q, auto& v) {
           if (q.type == ProbeSpec::Type::WallPressure) v.push_back(q.radius);
         });
       },
       "a distance"},
      {"probe.filter_cutoff", kNonNegative,
       [](P p) {
         return each(p.probes, [](const ProbeSpec& q, auto& v) {
           if (q.type == ProbeSpec::Type::Pressure || q.type == ProbeSpec::Type::WallPressure)
             v.push_back(q.filter_cutoff);
         });
       },
       "a frequency (0: unfiltered)"},
      {"output.frame_interval", kNonNegative, [](P p) { return one(p.output.frame_interval); },
       "a time between frames (0: first and last only)"},
      {"output.probe_interval", kNonNegative, [](P p) { return one(p.output.probe_interval); },
       "a time between samples (0: every step)"},
  };
  return table;
}

const Range& paramRange(std::string_view key) {
  for (const ParamRange& r : paramRanges())
    if (key == r.key) return r.range;
  throw Error(fmt::format("paramRange: no parameter '{}'", key));
}

std::string_view paramReason(std::string_view key) {
  for (const ParamRange& r : paramRanges())
    if (key == r.key) return r.why;
  return {};
}

void applySetup(CaseParams& p, Setup s) {
  const bool paper = s == Setup::Paper;
  p.fluid.q2 = paper ? 1e-12 : 0.02;
  p.numerics.density_diffusion = paper ? 0.0 : 0.1;
}

std::string faceName(const DomainFace& f) {
  return std::string(1, "xyz"[f.axis < 0 || f.axis > 2 ? 0 : f.axis]) + (f.upper ? "max" : "min");
}

void validate(const CaseParams& p) {
  require(p.dimension == 2 || p.dimension == 3, "case.dimension must be 2 or 3");
  for (const ParamRange& r : paramRanges())
    for (double v : r.values(p))
      require(r.range.contains(v),
              fmt::format("{} must be {}, got {}: {}", r.key, r.range.describe(), v, r.why));
  const auto& f = p.fluid;
  const int given = int(f.sound.c0.has_value()) + int(f.sound.k0.has_value()) +
                    int(f.sound.max_velocity.has_value());
  require(given == 1, "fluid: give exactly one of sound_speed, bulk_modulus, max_velocity");
  for (const auto& b : p.fluid_blocks) checkBox(b.box, p.dimension, "fluid_block");
  for (const auto& w : p.walls) checkBox(w.box, p.dimension, "wall");
  for (const auto& g : p.gates) checkBox(g.box, p.dimension, "gate");
  if (p.domain) checkBox(*p.domain, p.dimension, "domain");
  if (!p.outflow.empty() && !p.domain)
    throw Error("domain.outflow: the outflow faces are the domain's; give [domain] min and max");
  for (std::size_t k = 0; k < p.outflow.size(); ++k) {
    const DomainFace& face = p.outflow[k];
    if (face.axis < 0 || face.axis >= p.dimension)
      throw Error("domain.outflow: face " + std::to_string(k) + " is not a face of a " +
                  std::to_string(p.dimension) + "D domain");
    for (std::size_t j = 0; j < k; ++j)
      if (p.outflow[j] == face)
        throw Error("domain.outflow: \"" + faceName(face) + "\" is given twice");
  }
  for (std::size_t k = 0; k < p.probes.size(); ++k) {
    require(!p.probes[k].name.empty(), "probe: every probe needs a name");
    for (std::size_t j = 0; j < k; ++j)
      require(p.probes[j].name != p.probes[k].name,
              "probe: duplicate name '" + p.probes[k].name + "'");
  }
}

}  // namespace sph
