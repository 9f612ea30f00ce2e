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
#include <sph/Probes.hpp>
#include <sstream>
#include <utility>
#include <vector>

#include "SolidSection.hpp"

#if !TOML_EXCEPTIONS
#error "CaseFile.cpp needs toml++ with exceptions enabled"
#endif

#include "CaseReader.hpp"

namespace fsi {
namespace caseread {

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
  static constexpr sph::BoundaryType kBoundaries[] = {
      sph::BoundaryType::Dynamic, sph::BoundaryType::Modified, sph::BoundaryType::Generalized};
  n.boundary = kBoundaries[choiceOr(t, "boundary")];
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
    if (t.get("name") != nullptr) {
      std::vector<std::string> taken;
      for (const sph::WallSpec& other : p.walls)
        if (!other.name.empty()) taken.push_back(other.name);
      w.name = uniqueName(t, "names the loads file loads/<name>.csv", taken, "wall name",
                          " (walls, bodies and solids share one namespace)");
    }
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
    if (!sph::isSensor(pr))
      forbid(t, "filter_cutoff",
             fmt::format("only allowed when type = \"pressure\" or \"wall_pressure\" (the "
                         "sensors), not with type = \"{}\"",
                         *string(t, "type")));
    pr.filter_cutoff = numberOr(t, "filter_cutoff");
    p.probes.push_back(pr);
  }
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
  for (const sph::WallSpec& w : p.walls)
    if (!w.name.empty()) names.push_back(w.name);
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

}  // namespace caseread

using caseread::Reader;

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
