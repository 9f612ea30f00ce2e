/// \file Validate.cpp
/// The whole case's checks (Validate.hpp): the structures' ranges, the
/// solids' coupling, geometry, and a solid's stiffness against the water.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fsi/Error.hpp>
#include <fsi/Validate.hpp>
#include <limits>
#include <sph/Error.hpp>
#include <sph/Geometry.hpp>

namespace fsi {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr sph::Range kPositive{0.0, kInf, true, false};
constexpr sph::Range kNonNegative{0.0, kInf, false, false};

using Values = std::vector<double>;

template <class F>
Values eachBody(const Case& c, F f) {
  Values v;
  for (const BodySpec& b : c.bodies) f(b, v);
  return v;
}
template <class F>
Values eachSolid(const Case& c, F f) {
  Values v;
  for (const SolidSpec& s : c.solids) f(s, v);
  return v;
}
template <class F>
Values eachDof(const Case& c, Dof::Mode mode, F f) {
  Values v;
  for (const BodySpec& b : c.bodies)
    for (const Dof& d : b.dofs)
      if (d.mode == mode) v.push_back(f(d));
  return v;
}

std::vector<ParamRange> buildRanges() {
  using R = sph::Range;
  return {
      {"body.radius", kPositive,
       [](const Case& c) {
         return eachBody(c, [](const BodySpec& b, Values& v) {
           if (b.shape == BodySpec::Shape::Cylinder) v.push_back(b.radius);
         });
       },
       "a cylinder's radius"},
      {"body.length", kPositive,
       [](const Case& c) {
         return eachBody(c, [&](const BodySpec& b, Values& v) {
           if (b.shape == BodySpec::Shape::Cylinder && c.fluid.dimension == 3)
             v.push_back(b.length);
         });
       },
       "a 3D cylinder's length"},
      {"body.density", kPositive,
       [](const Case& c) {
         return eachBody(c, [](const BodySpec& b, Values& v) {
           if (!b.mass) v.push_back(b.density);
         });
       },
       "the body's mass follows from it"},
      {"body.mass", kPositive,
       [](const Case& c) {
         return eachBody(c, [](const BodySpec& b, Values& v) {
           if (b.mass) v.push_back(*b.mass);
         });
       },
       "a mass"},
      {"body.layers", R{1.0, 10.0},
       [](const Case& c) {
         return eachBody(c, [](const BodySpec& b, Values& v) { v.push_back(b.layers); });
       },
       "the fluid's kernel support needs 2h / dp layers of boundary particles (3 for h = 1.3 "
       "dp); more than 10 only costs"},
      {"body.substeps", R{1.0, 1000.0},
       [](const Case& c) {
         return eachBody(c, [](const BodySpec& b, Values& v) { v.push_back(b.substeps); });
       },
       "structure steps per fluid step"},
      {"body.spring.stiffness", kNonNegative,
       [](const Case& c) {
         return eachDof(c, Dof::Mode::Spring, [](const Dof& d) { return d.stiffness; });
       },
       "a spring pulls back"},
      {"body.spring.damping", kNonNegative,
       [](const Case& c) {
         return eachDof(c, Dof::Mode::Spring, [](const Dof& d) { return d.damping; });
       },
       "damping takes energy out"},
      {"body.prescribed.frequency", kNonNegative,
       [](const Case& c) {
         return eachDof(c, Dof::Mode::Prescribed, [](const Dof& d) { return d.law.frequency; });
       },
       "a frequency"},
      {"solid.youngs_modulus", kPositive,
       [](const Case& c) {
         return eachSolid(c, [](const SolidSpec& s, Values& v) {
           v.push_back(s.solid.material.youngs_modulus);
         });
       },
       "a stiffness"},
      {"solid.poisson_ratio", R{0.0, 0.5, false, true},
       [](const Case& c) {
         return eachSolid(
             c, [](const SolidSpec& s, Values& v) { v.push_back(s.solid.material.poisson_ratio); });
       },
       "0.5 is incompressible: the Lame coefficient lambda is infinite"},
      {"solid.density", kPositive,
       [](const Case& c) {
         return eachSolid(
             c, [](const SolidSpec& s, Values& v) { v.push_back(s.solid.material.density); });
       },
       "the mass matrix must be invertible"},
      {"solid.rayleigh_mass", kNonNegative,
       [](const Case& c) {
         return eachSolid(
             c, [](const SolidSpec& s, Values& v) { v.push_back(s.solid.rayleigh_mass); });
       },
       "damping takes energy out"},
      {"solid.rayleigh_stiffness", kNonNegative,
       [](const Case& c) {
         return eachSolid(
             c, [](const SolidSpec& s, Values& v) { v.push_back(s.solid.rayleigh_stiffness); });
       },
       "damping takes energy out"},
      {"solid.spectral_radius", R{0.0, 1.0},
       [](const Case& c) {
         return eachSolid(
             c, [](const SolidSpec& s, Values& v) { v.push_back(s.solid.spectral_radius); });
       },
       "generalized-alpha is unstable outside [0, 1]"},
      {"solid.layers", R{1.0, 10.0},
       [](const Case& c) {
         return eachSolid(c, [](const SolidSpec& s, Values& v) { v.push_back(s.layers); });
       },
       "the fluid's kernel support needs 2h / dp layers of interface particles (3 for h = 1.3 "
       "dp); more than 10 only costs"},
      {"solid.coupling_tolerance", kPositive,
       [](const Case& c) {
         return eachSolid(c,
                          [](const SolidSpec& s, Values& v) { v.push_back(s.coupling_tolerance); });
       },
       "a relative residual"},
      {"solid.coupling_iterations", R{1.0, 200.0},
       [](const Case& c) {
         return eachSolid(
             c, [](const SolidSpec& s, Values& v) { v.push_back(s.coupling_iterations); });
       },
       "sub-iterations per step"},
      {"solid.advance_every", R{1.0, 1000.0},
       [](const Case& c) {
         return eachSolid(c, [](const SolidSpec& s, Values& v) { v.push_back(s.advance_every); });
       },
       "fluid steps per solid step"},
      {"solid.prescribed.ramp_time", kNonNegative,
       [](const Case& c) {
         return eachSolid(c, [](const SolidSpec& s, Values& v) {
           for (const PrescribedDisplacement& p : s.solid.constraints) v.push_back(p.ramp_time);
         });
       },
       "a duration"},
      {"run.checkpoint_steps", kNonNegative,
       [](const Case& c) { return Values{static_cast<double>(c.run.checkpoint_steps)}; },
       "0 means not by steps"},
      {"run.checkpoint_seconds", kNonNegative,
       [](const Case& c) { return Values{c.run.checkpoint_seconds}; }, "0 means not by wall time"},
      {"run.checkpoints_kept", R{1.0, kInf},
       [](const Case& c) { return Values{static_cast<double>(c.run.checkpoints_kept)}; },
       "a restart needs one"},
      {"run.min_dt_ratio", R{0.0, 1.0, true, true},
       [](const Case& c) { return Values{c.run.min_dt_ratio}; },
       "a fraction of the first step's dt"},
      {"run.max_lost_fraction", R{0.0, 1.0},
       [](const Case& c) { return Values{c.run.max_lost_fraction}; }, "a fraction of the fluid"},
  };
}

/// "[x, y] to [x, y]" of a box.
std::string boxText(const sph::Box& b, int D) {
  std::string lo, hi;
  for (int d = 0; d < D; ++d) {
    lo += fmt::format("{}{:g}", d ? ", " : "", b.min[d]);
    hi += fmt::format("{}{:g}", d ? ", " : "", b.max[d]);
  }
  return fmt::format("[{}] to [{}]", lo, hi);
}

/// "body[1]" and the like: the key of entry k of an array of tables.
std::string entry(const char* section, std::size_t k, const char* key = nullptr) {
  return fmt::format("{}[{}]{}{}", section, k, key ? "." : "", key ? key : "");
}

constexpr double kEps = 1e-9;  // [m]: boxes that touch are not overlapping

/// The overlap of two boxes, or nothing (every extent > kEps).
bool intersection(const sph::Box& a, const sph::Box& b, int D, sph::Box& out) {
  for (int d = 0; d < D; ++d) {
    out.min[d] = std::max(a.min[d], b.min[d]);
    out.max[d] = std::min(a.max[d], b.max[d]);
    if (out.max[d] - out.min[d] <= kEps) return false;
  }
  return true;
}

bool within(const sph::Box& in, const sph::Box& out, int D) {
  for (int d = 0; d < D; ++d)
    if (in.min[d] < out.min[d] - kEps || in.max[d] > out.max[d] + kEps) return false;
  return true;
}

/// A structure's extent: its box, its cylinder's bounding box, its mesh's.
sph::Box extentOf(const BodySpec& b, int D) {
  if (b.shape == BodySpec::Shape::Box) return b.box;
  sph::Box e;
  for (int d = 0; d < D; ++d) {
    const double half = D == 3 && d == b.axis ? 0.5 * b.length : b.radius;
    e.min[d] = b.centre[d] - half;
    e.max[d] = b.centre[d] + half;
  }
  return e;
}
sph::Box extentOf(const SolidSpec& s, int D) {
  sph::Box e;
  for (int d = 0; d < D; ++d) e.min[d] = kInf, e.max[d] = -kInf;
  for (const Vec3& x : s.solid.mesh.nodes)
    for (int d = 0; d < D; ++d) {
      e.min[d] = std::min(e.min[d], x[d]);
      e.max[d] = std::max(e.max[d], x[d]);
    }
  return e;
}

/// The part of a wall's particles a structure of extent e reaches into:
/// how deep (0: not at all). A block wall is its box; a tank's wall is the
/// shell of `layers` dp around its inner box (no lid when its top is open).
double intoWall(const sph::Box& e, const sph::WallSpec& w, double dp, int D) {
  sph::Box region = w.box, cut;
  if (w.shape == sph::WallSpec::Shape::Tank) {
    for (int d = 0; d < D; ++d) {
      region.min[d] -= w.layers * dp;
      if (!(w.open_top && d == D - 1)) region.max[d] += w.layers * dp;
    }
  }
  if (!intersection(e, region, D, cut)) return 0.0;
  if (w.shape == sph::WallSpec::Shape::Tank && within(cut, w.box, D)) return 0.0;
  // How far into it: the shortest way out of the overlap.
  double depth = kInf;
  for (int d = 0; d < D; ++d) depth = std::min(depth, cut.max[d] - cut.min[d]);
  if (w.shape == sph::WallSpec::Shape::Tank) {
    depth = 0.0;  // into the shell: beyond the inner box
    for (int d = 0; d < D; ++d)
      depth = std::max({depth, w.box.min[d] - e.min[d], e.max[d] - w.box.max[d]});
  }
  return depth;
}

void checkRanges(const Case& c, std::vector<CaseIssue>& out) {
  for (const ParamRange& r : paramRanges()) {
    const Values v = r.values(c);
    const std::string key = r.key;
    const auto dot = key.find('.');
    const std::string section = key.substr(0, dot);
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (std::isfinite(v[k]) && r.range.contains(v[k])) continue;
      // A key of a section's entries names the entry; a nested one (a
      // body's spring) names its kind, the message its number.
      const bool nested = std::count(key.begin(), key.end(), '.') > 1;
      const std::string at =
          section == "run" || nested ? key : entry(section.c_str(), k, key.substr(dot + 1).c_str());
      out.push_back(
          {at, fmt::format("must be {}, got {:g}{}: {}", r.range.describe(), v[k],
                           nested ? fmt::format(" (entry {})", k) : std::string(), r.why)});
    }
  }
}

void checkSolids(const Case& c, std::vector<CaseIssue>& out) {
  const int D = c.fluid.dimension;
  for (std::size_t k = 0; k < c.solids.size(); ++k) {
    const SolidSpec& s = c.solids[k];
    if (s.solid.mesh.dim != D)
      out.push_back(
          {entry("solid", k), fmt::format("its mesh is {}D in a {}D case", s.solid.mesh.dim, D)});
    if (k > 0 && (s.coupling != c.solids[0].coupling ||
                  s.coupling_tolerance != c.solids[0].coupling_tolerance ||
                  s.coupling_iterations != c.solids[0].coupling_iterations))
      out.push_back({entry("solid", k),
                     "coupling, coupling_tolerance and coupling_iterations must be the same in "
                     "every [[solid]] (the coupler iterates them together)"});
    if (s.advance_every > 1 && s.coupling != Coupling::Explicit)
      out.push_back({entry("solid", k, "advance_every"),
                     "advance_every > 1 needs coupling = \"explicit\" (implicit sub-iterations "
                     "repeat every fluid step)"});
    try {
      validate(s.solid);
    } catch (const Error& e) {
      out.push_back({entry("solid", k), e.what()});
    }
    // Plausibility: the water's own hydrostatic pressure over the fluid's
    // height must strain the material by less than 1 % (a modulus given
    // in MPa instead of Pa fails this by a million).
    double lo = kInf, hi = -kInf;
    for (const sph::FluidBlock& b : c.fluid.fluid_blocks) {
      lo = std::min(lo, b.box.min[D - 1]);
      hi = std::max(hi, b.box.max[D - 1]);
    }
    const auto g = c.fluid.gravityVector();
    const double pressure =
        c.fluid.fluid.rho0 * std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) * (hi - lo);
    const double E = s.solid.material.youngs_modulus;
    if (hi > lo && E > 0.0 && E < 100.0 * pressure)
      out.push_back({entry("solid", k, "youngs_modulus"),
                     fmt::format("E = {:g} Pa is below 100 times the water's hydrostatic pressure "
                                 "over its height ({:.4g} Pa): the solid would strain by more than "
                                 "1 % under its own water and likely turn inside out. Is E in Pa "
                                 "(10 MPa is 1e7)?",
                                 E, pressure),
                     true});
  }
}

void checkGeometry(const Case& c, std::vector<CaseIssue>& out) {
  const sph::CaseParams& p = c.fluid;
  const int D = p.dimension;
  const double dp = p.numerics.spacing;
  // Fluid outside the tank it is meant to fill: its particles would fall
  // out of the domain, or the sites inside the tank's walls would silently
  // not be created.
  std::vector<std::size_t> tanks;
  for (std::size_t j = 0; j < p.walls.size(); ++j)
    if (p.walls[j].shape == sph::WallSpec::Shape::Tank) tanks.push_back(j);
  for (std::size_t k = 0; k < p.fluid_blocks.size() && !tanks.empty(); ++k) {
    const sph::Box& b = p.fluid_blocks[k].box;
    bool inside = false;
    for (std::size_t j : tanks) inside = inside || within(b, p.walls[j].box, D);
    if (inside) continue;
    bool reported = false;
    for (std::size_t j : tanks) {
      sph::Box cut;
      if (reported || !intersection(b, p.walls[j].box, D, cut)) continue;
      out.push_back({entry("fluid_block", k, "max"),
                     fmt::format("the block {} reaches past the inside of wall[{}] (a tank, {}): "
                                 "the fluid sites in and beyond its walls would not be created",
                                 boxText(b, D), j, boxText(p.walls[j].box, D))});
      reported = true;
    }
    if (!reported)
      out.push_back({entry("fluid_block", k, "min"),
                     fmt::format("the block {} lies outside every tank [[wall]] ({}): its water "
                                 "would fall out of the domain",
                                 boxText(b, D), boxText(p.walls[tanks[0]].box, D))});
  }
  // A box whose extent is not a whole number of spacings: its particles
  // fill the nearest whole number (at min + (i + 1/2) dp, sph::buildParticles
  // and fsi::bodyPoints), so its max face moves. Said, not refused: a
  // coarser --spacing than the case's own rounds most geometries.
  auto onLattice = [&](const sph::Box& b, const std::string& key, const std::string& who) {
    static constexpr char kAxes[] = "xyz";
    for (int d = 0; d < D; ++d) {
      const double extent = b.max[d] - b.min[d];
      const long n = sph::latticeSites(b.min[d], b.max[d], dp);
      const double built = b.min[d] + static_cast<double>(n) * dp;
      if (std::abs(built - b.max[d]) <= 0.05 * dp) continue;
      out.push_back({key,
                     fmt::format("{} ({}): its {} extent {:g} m is {:.4g} spacings of dp = {:g} m; "
                                 "its particles fill {}, so its face at {} = {:g} m is built at "
                                 "{:.6g} m ({:+.2g} dp). Make the extent a whole number of dp to "
                                 "keep the geometry",
                                 who, boxText(b, D), kAxes[d], extent, extent / dp, dp, n, kAxes[d],
                                 b.max[d], built, (built - b.max[d]) / dp),
                     true});
    }
  };
  for (std::size_t k = 0; k < p.fluid_blocks.size(); ++k)
    onLattice(p.fluid_blocks[k].box, entry("fluid_block", k, "max"), "the block");
  for (std::size_t k = 0; k < p.walls.size(); ++k)
    onLattice(p.walls[k].box, entry("wall", k, "max"),
              p.walls[k].shape == sph::WallSpec::Shape::Tank ? "the tank's inside" : "the block");
  for (std::size_t k = 0; k < p.gates.size(); ++k)
    if (p.gates[k].motion != sph::GateSpec::Motion::Remove)
      onLattice(p.gates[k].box, entry("gate", k, "max"), "the gate");
  for (std::size_t k = 0; k < c.bodies.size(); ++k)
    if (c.bodies[k].shape == BodySpec::Shape::Box)
      onLattice(c.bodies[k].box, entry("body", k, "max"), "the body '" + c.bodies[k].name + "'");
  // A structure sunk into a wall: its particles would overlap the wall's.
  auto intoWalls = [&](const sph::Box& e, const std::string& key, const std::string& who) {
    for (std::size_t j = 0; j < p.walls.size(); ++j) {
      const double depth = intoWall(e, p.walls[j], dp, D);
      if (depth > 0.5 * dp)
        out.push_back({key, fmt::format("{} ({}) reaches {:.3g} m ({:.2g} dp) into wall[{}] ({}, "
                                        "{}): its particles would overlap the wall's; move it "
                                        "out of the wall or shorten it",
                                        who, boxText(e, D), depth, depth / dp, j,
                                        p.walls[j].shape == sph::WallSpec::Shape::Tank
                                            ? "a tank's walls around"
                                            : "a block",
                                        boxText(p.walls[j].box, D))});
    }
  };
  for (std::size_t k = 0; k < c.bodies.size(); ++k)
    intoWalls(extentOf(c.bodies[k], D), entry("body", k, "min"),
              "the body '" + c.bodies[k].name + "'");
  for (std::size_t k = 0; k < c.solids.size(); ++k)
    intoWalls(extentOf(c.solids[k], D), entry("solid", k),
              "the solid '" + c.solids[k].solid.name + "'");
  // Probes: a wall-pressure probe on no face; a point probe inside a block
  // wall or a body (it would read no fluid).
  for (std::size_t k = 0; k < p.probes.size(); ++k) {
    const sph::ProbeSpec& pr = p.probes[k];
    if (pr.type == sph::ProbeSpec::Type::WallPressure && !sph::wallFaceAt(p, pr.position, dp))
      out.push_back({entry("probe", k, "position"),
                     fmt::format("the wall-pressure probe '{}' is on no wall face: it must lie on "
                                 "the wetted face of a [[wall]] or within dp = {:g} m of it in the "
                                 "fluid",
                                 pr.name, dp)});
    if (pr.type != sph::ProbeSpec::Type::Pressure && pr.type != sph::ProbeSpec::Type::Velocity)
      continue;
    auto inBox = [&](const sph::Box& b) {  // strictly: a probe on a face is in the fluid
      for (int d = 0; d < D; ++d)
        if (pr.position[d] <= b.min[d] + kEps || pr.position[d] >= b.max[d] - kEps) return false;
      return true;
    };
    auto inside = [&](const std::string& what) {
      out.push_back({entry("probe", k, "position"),
                     fmt::format("the probe '{}' lies inside {}, where there is no fluid to read",
                                 pr.name, what)});
    };
    for (std::size_t j = 0; j < p.walls.size(); ++j)
      if (p.walls[j].shape == sph::WallSpec::Shape::Block && inBox(p.walls[j].box))
        inside(fmt::format("wall[{}] (a block)", j));
    for (const BodySpec& b : c.bodies) {
      bool in = true;
      if (b.shape == BodySpec::Shape::Box) {
        in = inBox(b.box);
      } else {
        double r2 = 0.0;
        for (int d = 0; d < D; ++d) {
          if (D == 3 && d == b.axis) {
            in = in && std::abs(pr.position[d] - b.centre[d]) < 0.5 * b.length;
            continue;
          }
          r2 += (pr.position[d] - b.centre[d]) * (pr.position[d] - b.centre[d]);
        }
        in = in && r2 < b.radius * b.radius;
      }
      if (in) inside("the body '" + b.name + "'");
    }
  }
  for (std::size_t k = 0; k < c.load_meshes.size(); ++k)
    if (c.load_meshes[k].body >= c.bodies.size())
      out.push_back({entry("load_mesh", k, "body"), "names no [[body]] of the case"});
}

}  // namespace

const std::vector<ParamRange>& paramRanges() {
  static const std::vector<ParamRange> ranges = buildRanges();
  return ranges;
}

const sph::Range& paramRange(std::string_view key) {
  for (const ParamRange& r : paramRanges())
    if (key == r.key) return r.range;
  throw Error("fsi::paramRange: no parameter '" + std::string(key) + "'");
}

std::vector<CaseIssue> checkCase(const Case& c) {
  std::vector<CaseIssue> out;
  checkRanges(c, out);
  checkSolids(c, out);
  checkGeometry(c, out);
  return out;
}

std::vector<std::string> validate(const Case& c) {
  try {
    sph::validate(c.fluid);
  } catch (const sph::Error& e) {
    throw CaseError(e.what());
  }
  std::vector<std::string> warnings;
  for (const CaseIssue& i : checkCase(c)) {
    const std::string text = i.key.empty() ? i.message : "key '" + i.key + "': " + i.message;
    if (!i.warning) throw CaseError(text);
    warnings.push_back(text);
  }
  return warnings;
}

}  // namespace fsi
