/// \file CaseFile.cpp
/// TOML case file -> sph::CaseParams and the bodies. The keys, ranges,
/// defaults and options come from the case schema (CaseSchema.cpp); each
/// section's reader here adds what a table cannot say (keys that depend on
/// each other, names, geometry that cannot be meant).
#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fsi/Case.hpp>
#include <fsi/Error.hpp>
#include <fsi/Validate.hpp>
#include <fstream>
#include <map>
#include <optional>
#include <sph/Geometry.hpp>
#include <sstream>
#include <utility>
#include <vector>

#include "SolidSection.hpp"
#include "TomlReader.hpp"

#if !TOML_EXCEPTIONS
#error "CaseFile.cpp needs toml++ with exceptions enabled"
#endif

namespace fsi {
namespace {

class Reader : TomlReader {
 public:
  explicit Reader(const std::string& file) : TomlReader(file) {}
  Case read(const toml::table& top);

 private:
  void readCase(const Table& top, sph::CaseParams& p);
  void readFluid(const Table& top, sph::FluidParams& f) const;
  void readNumerics(const Table& top, sph::NumericsParams& n) const;
  void readPhysics(const Table& top, sph::CaseParams& p) const;
  void readFluidBlocks(const Table& top, sph::CaseParams& p) const;
  void readWalls(const Table& top, sph::CaseParams& p) const;
  void readGates(const Table& top, sph::CaseParams& p) const;
  void readDomain(const Table& top, sph::CaseParams& p) const;
  void readOutput(const Table& top, sph::OutputParams& o) const;
  void readProbes(const Table& top, sph::CaseParams& p) const;
  void readBodies(const Table& top, Case& c) const;
  void readPetsc(const Table& top, Case& c) const;
  void readRun(const Table& top, Case& c) const;
  void readLoadMeshes(const Table& top, Case& c) const;
  void checkCase(const Table& top, Case& c) const;
  toml::source_position positionOf(const Table& top, const std::string& key) const;
  bool paper_ = false;  ///< [numerics] setup = "paper"
  /// The DOF named by key `key` of `t` ("x", "y", "z", "rx", "ry", "rz").
  std::size_t dofIndex(const Table& t, std::string_view key, const toml::node& n) const;
};

// ---------------------------------------------------------------------------

void Reader::readCase(const Table& top, sph::CaseParams& p) {
  const Table t = subTable(top, "case");
  if (t.tbl == nullptr) missing(top, "case", "the [case] table with name and dimension");
  checkKeys(t);

  const std::optional<std::string> name = string(t, "name");
  if (!name) missing(t, "name", "name of the case: letters, digits, '_' and '-'");
  if (!isIdentifier(*name, true)) {
    failKey(*t.get("name"), t.keyOf("name"),
            fmt::format("must be letters, digits, '_' and '-' only ([A-Za-z0-9_-]+), got \"{}\"",
                        escaped(*name)));
  }
  p.name = *name;

  const toml::node* dn = t.get("dimension");
  if (dn == nullptr) missing(t, "dimension", "2 or 3");
  const auto* di = dn->as_integer();
  if (di == nullptr) wrongType(*dn, t.keyOf("dimension"), "an integer");
  if (di->get() != 2 && di->get() != 3) {
    failKey(*dn, t.keyOf("dimension"), fmt::format("must be 2 or 3, got {}", di->get()));
  }
  dim_ = static_cast<int>(di->get());
  p.dimension = dim_;
}

void Reader::readFluid(const Table& top, sph::FluidParams& f) const {
  const Table t = subTable(top, "fluid");
  checkKeys(t);
  f.rho0 = numberOr(t, "density");
  f.gamma = numberOr(t, "gamma");

  // Exactly one of the three ways of fixing c0; the second one in the file is the error.
  const std::string_view first = [&]() -> std::string_view {
    std::string_view found;
    for (std::string_view k : {"sound_speed", "bulk_modulus", "max_velocity"}) {
      if (t.get(k) == nullptr) continue;
      if (found.empty() || before(t.keyPos(k), t.keyPos(found))) found = k;
    }
    return found;
  }();
  for (std::string_view k : {"sound_speed", "bulk_modulus", "max_velocity"}) {
    if (t.get(k) == nullptr || k == first) continue;
    fail(t.keyPos(k),
         fmt::format("key '{}': only one of sound_speed, bulk_modulus and max_velocity may be "
                     "given, but '{}' is given too (line {})",
                     t.keyOf(k), t.keyOf(first), t.keyPos(first).line));
  }
  f.sound.c0 = number(t, "sound_speed");
  f.sound.k0 = number(t, "bulk_modulus");
  f.sound.max_velocity = number(t, "max_velocity");
  if (first.empty()) {
    missing(t, "sound_speed", "or bulk_modulus or max_velocity: fixes c0 of the Murnaghan EOS");
  }

  f.viscosity = numberOr(t, "viscosity");
  f.q1 = numberOr(t, "q1");
  f.q2 = number(t, "q2").value_or(paper_ ? 1e-12 : spec(t, "q2").number());
  f.boundary_viscosity = numberOr(t, "boundary_viscosity");
}

void Reader::readNumerics(const Table& top, sph::NumericsParams& n) const {
  const Table t = subTable(top, "numerics");
  if (t.tbl == nullptr) {
    missing(top, "numerics", "the [numerics] table with at least spacing and end_time");
  }
  checkKeys(t);
  n.spacing = requiredNumber(t, "spacing", "initial particle spacing dp [m]");
  n.kernel =
      choiceOr(t, "kernel") == 0 ? sph::KernelType::CubicSpline : sph::KernelType::WendlandC2;
  n.h_factor = numberOr(t, "h_factor");
  n.cfl = numberOr(t, "cfl");
  n.max_dt = numberOr(t, "max_dt");
  n.shepard_every = integerOr(t, "shepard_every");
  n.density_diffusion =
      number(t, "density_diffusion").value_or(paper_ ? 0.0 : spec(t, "density_diffusion").number());
  n.boundary =
      choiceOr(t, "boundary") == 0 ? sph::BoundaryType::Dynamic : sph::BoundaryType::Modified;
  n.end_time = requiredNumber(t, "end_time", "simulated time [s]");
}

void Reader::readPhysics(const Table& top, sph::CaseParams& p) const {
  const Table t = subTable(top, "physics");
  checkKeys(t);
  if (const auto g = vector(t, "gravity", static_cast<std::size_t>(dim_), perDimension())) {
    p.gravity = *g;
  }
}

void Reader::readFluidBlocks(const Table& top, sph::CaseParams& p) const {
  const std::vector<Table> blocks = entries(top, "fluid_block");
  if (blocks.empty()) {
    const std::string_view meaning =
        "at least one [[fluid_block]] with min and max: the fluid at t = 0";
    if (const toml::node* n = top.get("fluid_block")) {
      failKey(*n, "fluid_block", fmt::format("must not be empty ({})", meaning));
    }
    missing(top, "fluid_block", meaning);
  }
  for (const Table& t : blocks) {
    checkKeys(t);
    sph::FluidBlock b;
    b.box = box(t);
    b.hydrostatic = booleanOr(t, "hydrostatic");
    p.fluid_blocks.push_back(b);
  }
}

void Reader::readWalls(const Table& top, sph::CaseParams& p) const {
  for (const Table& t : entries(top, "wall")) {
    checkKeys(t);
    sph::WallSpec w;
    const auto shape = choice(t, "shape");
    if (!shape) missing(t, "shape", "\"tank\" or \"block\"");
    w.shape = *shape == 0 ? sph::WallSpec::Shape::Tank : sph::WallSpec::Shape::Block;
    w.box = box(t);
    w.layers = integerOr(t, "layers");
    if (w.shape == sph::WallSpec::Shape::Block) {
      forbid(t, "open_top", "only allowed when shape = \"tank\", not with shape = \"block\"");
    }
    w.open_top = booleanOr(t, "open_top");
    p.walls.push_back(w);
  }
}

void Reader::readGates(const Table& top, sph::CaseParams& p) const {
  for (const Table& t : entries(top, "gate")) {
    checkKeys(t);
    sph::GateSpec g;
    g.box = box(t);
    g.motion =
        choiceOr(t, "motion") == 0 ? sph::GateSpec::Motion::Remove : sph::GateSpec::Motion::Lift;
    if (g.motion == sph::GateSpec::Motion::Remove) {
      forbid(t, "speed", "only allowed when motion = \"lift\", not with motion = \"remove\"");
      forbid(t, "start_time",
             "only allowed when motion = \"lift\" (a removed gate is gone at t = 0)");
    } else {
      g.speed = requiredNumber(t, "speed", "lift speed [m/s], required when motion = \"lift\"");
    }
    g.start_time = numberOr(t, "start_time");
    p.gates.push_back(g);
  }
}

void Reader::readDomain(const Table& top, sph::CaseParams& p) const {
  const Table t = subTable(top, "domain");
  if (t.tbl == nullptr) return;
  checkKeys(t);
  p.domain = box(t);
  const std::vector<std::string> faces = strings(t, "outflow");
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const toml::node& at = *t.get("outflow")->as_array()->get(k);
    std::optional<sph::DomainFace> face;
    for (int d = 0; d < dim_; ++d)
      for (bool upper : {false, true})
        if (sph::faceName({d, upper}) == faces[k]) face = sph::DomainFace{d, upper};
    if (!face)
      failKey(
          at, t.keyOf("outflow"),
          fmt::format("\"{}\" is not a face of the {}D domain ({})", escaped(faces[k]), dim_,
                      dim_ == 2 ? "\"xmin\", \"xmax\", \"ymin\", \"ymax\""
                                : "\"xmin\", \"xmax\", \"ymin\", \"ymax\", \"zmin\", \"zmax\""));
    if (std::find(p.outflow.begin(), p.outflow.end(), *face) != p.outflow.end())
      failKey(at, t.keyOf("outflow"), fmt::format("\"{}\" is given twice", faces[k]));
    p.outflow.push_back(*face);
  }
}

void Reader::readOutput(const Table& top, sph::OutputParams& o) const {
  const Table t = subTable(top, "output");
  checkKeys(t);
  o.frame_interval = numberOr(t, "frame_interval");
  o.probe_interval = numberOr(t, "probe_interval");
}

void Reader::readProbes(const Table& top, sph::CaseParams& p) const {
  std::map<std::string, std::pair<std::string, toml::source_index>> seen;  // name -> (key, line)
  for (const Table& t : entries(top, "probe")) {
    checkKeys(t);
    sph::ProbeSpec pr;

    const std::optional<std::string> name = string(t, "name");
    if (!name) missing(t, "name", "name of the probe in the output: letters, digits and '_'");
    const toml::node& nameNode = *t.get("name");
    if (!isIdentifier(*name, false)) {
      failKey(nameNode, t.keyOf("name"),
              fmt::format("must be letters, digits and '_' only ([A-Za-z0-9_]+), got \"{}\"",
                          escaped(*name)));
    }
    if (const auto it = seen.find(*name); it != seen.end()) {
      failKey(nameNode, t.keyOf("name"),
              fmt::format("duplicate probe name \"{}\" (already used by '{}' on line {})", *name,
                          it->second.first, it->second.second));
    }
    seen.emplace(*name, std::pair{t.keyOf("name"), nameNode.source().begin.line});
    pr.name = *name;

    const auto type = choice(t, "type");
    if (!type)
      missing(t, "type",
              "\"pressure\", \"surface_height\", \"front\", \"velocity\" or \"wall_pressure\"");
    const auto d = static_cast<std::size_t>(dim_);
    switch (*type) {
      case 0:
        pr.type = sph::ProbeSpec::Type::Pressure;
        pr.position =
            requiredVector(t, "position", d, perDimension(), "point where the pressure is sampled");
        break;
      case 1:
        pr.type = sph::ProbeSpec::Type::SurfaceHeight;
        pr.position = requiredVector(
            t, "position", d - 1, fmt::format("the horizontal position; dimension - 1 = {}", d - 1),
            "where the surface height is measured");
        break;
      case 3:
        pr.type = sph::ProbeSpec::Type::Velocity;
        pr.position =
            requiredVector(t, "position", d, perDimension(), "point where the velocity is sampled");
        break;
      case 4:
        pr.type = sph::ProbeSpec::Type::WallPressure;
        pr.position = requiredVector(t, "position", d, perDimension(),
                                     "a point on a wall face, or within dp of it in the fluid");
        break;
      default:
        pr.type = sph::ProbeSpec::Type::Front;
        forbid(t, "position", "not allowed when type = \"front\" (a front probe has no position)");
        break;
    }
    if (pr.type != sph::ProbeSpec::Type::Front) {
      forbid(t, "min_height",
             fmt::format("only allowed when type = \"front\", not with type = \"{}\"",
                         *string(t, "type")));
    }
    pr.min_height = numberOr(t, "min_height");
    if (pr.type != sph::ProbeSpec::Type::WallPressure)
      forbid(t, "radius",
             fmt::format("only allowed when type = \"wall_pressure\", not with type = \"{}\"",
                         *string(t, "type")));
    pr.radius = numberOr(t, "radius");
    p.probes.push_back(pr);
  }
}

std::size_t Reader::dofIndex(const Table& t, std::string_view key, const toml::node& n) const {
  const auto& names = schema::kDofNames;
  const auto* s = n.as_string();
  if (s == nullptr) wrongType(n, t.keyOf(key), "a string");
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (names[k] != s->get()) continue;
    if (dim_ == 2 && (k == 2 || k == 3 || k == 4))
      failKey(n, t.keyOf(key),
              fmt::format("\"{}\" is not a degree of freedom in 2D (x, y, rz)", s->get()));
    return k;
  }
  failKey(n, t.keyOf(key),
          fmt::format("must be one of \"x\", \"y\", \"z\", \"rx\", \"ry\", \"rz\", got \"{}\"",
                      escaped(s->get())));
}

void Reader::readBodies(const Table& top, Case& c) const {
  for (const Table& t : entries(top, "body")) {
    checkKeys(t);
    fsi::BodySpec b;
    std::vector<std::string> taken;
    for (const auto& other : c.bodies) taken.push_back(other.name);
    b.name = uniqueName(t, "names the loads file loads/<name>.csv", taken, "body name");
    const auto shape = choice(t, "shape");
    if (!shape) missing(t, "shape", "\"box\" or \"cylinder\"");
    if (*shape == 0) {
      b.shape = fsi::BodySpec::Shape::Box;
      b.box = box(t);
      for (const char* k : {"centre", "radius", "length", "axis"})
        forbid(t, k, "only allowed when shape = \"cylinder\"");
    } else {
      b.shape = fsi::BodySpec::Shape::Cylinder;
      for (const char* k : {"min", "max"}) forbid(t, k, "only allowed when shape = \"box\"");
      b.centre = requiredVector(t, "centre", static_cast<std::size_t>(dim_), perDimension(),
                                "centre of the cylinder [m]");
      b.radius = requiredNumber(t, "radius", "radius of the cylinder [m]");
      if (dim_ == 3) {
        b.length = requiredNumber(t, "length", "length of the cylinder [m]");
        b.axis = static_cast<int>(choiceOr(t, "axis"));
      } else {
        forbid(t, "length", "not allowed in 2D (the cylinder is a disc)");
        forbid(t, "axis", "not allowed in 2D (the cylinder is a disc)");
      }
    }
    const auto density = number(t, "density");
    const auto mass = number(t, "mass");
    if (density && mass) failKey(*t.get("mass"), t.keyOf("mass"), "give density or mass, not both");
    if (!density && !mass) missing(t, "density", "or mass: the body's mass follows from it");
    if (density) b.density = *density;
    if (mass) b.mass = *mass;
    b.layers = integerOr(t, "layers");
    b.substeps = integerOr(t, "substeps");
    if (const toml::node* f = t.get("fixed")) {
      const auto* arr = f->as_array();
      if (arr == nullptr) wrongType(*f, t.keyOf("fixed"), "an array");
      for (const toml::node& e : *arr) b.dofs[dofIndex(t, "fixed", e)].mode = fsi::Dof::Mode::Fixed;
    }
    for (const Table& s : entries(t, "spring")) {
      checkKeys(s);
      const toml::node* d = s.get("dof");
      if (d == nullptr) missing(s, "dof", "which degree of freedom the spring acts on");
      fsi::Dof& dof = b.dofs[dofIndex(s, "dof", *d)];
      dof.mode = fsi::Dof::Mode::Spring;
      dof.stiffness = requiredNumber(s, "stiffness", "[N/m] or [N m/rad]");
      dof.damping = numberOr(s, "damping");
    }
    for (const Table& s : entries(t, "prescribed")) {
      checkKeys(s);
      const toml::node* d = s.get("dof");
      if (d == nullptr) missing(s, "dof", "which degree of freedom follows the law");
      fsi::Dof& dof = b.dofs[dofIndex(s, "dof", *d)];
      dof.mode = fsi::Dof::Mode::Prescribed;
      dof.law.velocity = numberOr(s, "velocity");
      dof.law.amplitude = numberOr(s, "amplitude");
      dof.law.frequency = numberOr(s, "frequency");
      dof.law.phase = numberOr(s, "phase");
    }
    c.bodies.push_back(b);
  }
}

void Reader::readLoadMeshes(const Table& top, Case& c) const {
  for (const Table& t : entries(top, "load_mesh")) {
    checkKeys(t);
    LoadMeshSpec m;
    std::vector<std::string> taken;
    for (const auto& other : c.load_meshes) taken.push_back(other.name);
    m.name = uniqueName(t, "names the history loads/<name>_nodal.csv", taken, "load mesh name");
    const auto body = string(t, "body");
    if (!body) missing(t, "body", "the [[body]] whose loads the mesh receives");
    std::string names;
    m.body = c.bodies.size();
    for (std::size_t k = 0; k < c.bodies.size(); ++k) {
      if (c.bodies[k].name == *body) m.body = k;
      names += (k ? ", " : "") + c.bodies[k].name;
    }
    if (m.body == c.bodies.size())
      failKey(*t.get("body"), t.keyOf("body"),
              fmt::format("no [[body]] is named \"{}\" ({})", escaped(*body),
                          names.empty() ? "the case has none" : "bodies: " + names));
    const auto file = string(t, "mesh");
    if (!file) missing(t, "mesh", "the structural mesh file (.inp or .msh)");
    std::filesystem::path path(*file);
    if (path.is_relative()) path = std::filesystem::path(file_).parent_path() / path;
    try {
      m.mesh = fsi::readStructuralMesh(path.string(), dim_);
    } catch (const fsi::Error& e) {
      failKey(*t.get("mesh"), t.keyOf("mesh"), e.what());
    }
    c.load_meshes.push_back(std::move(m));
  }
}

void Reader::readPetsc(const Table& top, Case& c) const {
  const Table t = subTable(top, "petsc");
  checkKeys(t);
  c.petsc_options = string(t, "options").value_or("");
}

void Reader::readRun(const Table& top, Case& c) const {
  const Table t = subTable(top, "run");
  checkKeys(t);
  RunSpec& r = c.run;
  r.checkpoint_steps = integer(t, "checkpoint_steps").value_or(r.checkpoint_steps);
  r.checkpoint_seconds = numberOr(t, "checkpoint_seconds");
  r.checkpoints_kept = integerOr(t, "checkpoints_kept");
  r.min_dt_ratio = numberOr(t, "min_dt_ratio");
  r.max_lost_fraction = numberOr(t, "max_lost_fraction");
}

Case Reader::read(const toml::table& top_table) {
  const Table top{&top_table, "", "top level", ""};
  checkKeys(top);
  Case c;
  sph::CaseParams& p = c.fluid;
  readCase(top, p);  // first: sets the dimension the arrays are checked against
  {
    // The numerics preset, before the keys it gives defaults to.
    const Table n = subTable(top, "numerics");
    paper_ = n.tbl != nullptr && n.get("setup") != nullptr && choiceOr(n, "setup") == 1;
  }
  readFluid(top, p.fluid);
  readNumerics(top, p.numerics);
  readPhysics(top, p);
  readFluidBlocks(top, p);
  readWalls(top, p);
  readGates(top, p);
  readDomain(top, p);
  readOutput(top, p.output);
  readProbes(top, p);
  readBodies(top, c);
  std::vector<std::string> names;
  for (const fsi::BodySpec& b : c.bodies) names.push_back(b.name);
  c.solids = readSolids(top, file_, dim_, p, names);
  readLoadMeshes(top, c);
  readPetsc(top, c);
  readRun(top, c);
  checkCase(top, c);
  return c;
}

/// The whole case's checks (fsi::checkCase: the structures' ranges, the
/// solids' coupling, geometry), each error at its key's line; the warnings
/// kept in Case::warnings with their line.
void Reader::checkCase(const Table& top, Case& c) const {
  for (const CaseIssue& issue : fsi::checkCase(c)) {
    const toml::source_position at = positionOf(top, issue.key);
    const std::string text =
        issue.key.empty() ? issue.message : fmt::format("key '{}': {}", issue.key, issue.message);
    if (!issue.warning) fail(at, text);
    c.warnings.push_back(fmt::format("{}: warning: {}", location(file_, at), text));
  }
}

/// Where a key of an issue is written: "wall[2].max" (or the entry, its
/// name, where the key is not written), "run.min_dt_ratio", "" (the start).
toml::source_position Reader::positionOf(const Table& top, const std::string& key) const {
  toml::source_position start{1, 1};
  const auto bracket = key.find('[');
  if (bracket != std::string::npos) {
    const std::string section = key.substr(0, bracket);
    const std::size_t index = std::stoul(key.substr(bracket + 1));
    const auto dot = key.find("].");
    const std::vector<Table> all = entries(top, section);
    if (index >= all.size()) return start;
    const Table& t = all[index];
    const std::string sub = dot == std::string::npos ? "" : key.substr(dot + 2);
    if (!sub.empty() && t.get(sub)) return t.keyPos(sub);
    if (t.get("name")) return t.keyPos("name");
    return t.tbl->source().begin;
  }
  const auto dot = key.find('.');
  if (dot == std::string::npos) return start;
  const Table t = subTable(top, key.substr(0, dot));
  const std::string sub = key.substr(dot + 1);
  if (t.tbl != nullptr && sub.find('.') == std::string::npos && t.get(sub)) return t.keyPos(sub);
  if (t.tbl != nullptr) return t.tbl->source().begin;
  return start;
}

}  // namespace

Case parseFullCase(std::string_view text, const std::string& source) {
  toml::table top;
  try {
    top = toml::parse(text, std::string_view{source});
  } catch (const toml::parse_error& e) {
    throw CaseError(
        fmt::format("{}: error: {}", location(source, e.source().begin), escaped(e.description())));
  }
  return Reader(source).read(top);
}

Case loadFullCase(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw CaseError(fmt::format("{}: error: cannot open case file: it is a directory", path));
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw CaseError(fmt::format("{}: error: cannot open case file: {}", path,
                                errno != 0 ? std::strerror(errno) : "unknown reason"));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw CaseError(fmt::format("{}: error: cannot read case file", path));
  return parseFullCase(text.str(), path);
}

sph::CaseParams loadCase(const std::string& path) { return loadFullCase(path).fluid; }

sph::CaseParams parseCase(std::string_view text, const std::string& source) {
  return parseFullCase(text, source).fluid;
}

}  // namespace fsi
