/// \file CaseStructures.cpp
/// The case file's structures and run: [[body]] (with its springs and
/// prescribed motions), [[load_mesh]], [petsc], [run]. The [[solid]]
/// sections are SolidSection.cpp's.
#include <fmt/format.h>

#include <filesystem>
#include <fsi/Error.hpp>

#include "CaseReader.hpp"

namespace fsi::caseread {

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
    for (const sph::WallSpec& w : c.fluid.walls)
      if (!w.name.empty()) taken.push_back(w.name);
    b.name = uniqueName(t, "names the loads file loads/<name>.csv", taken, "name",
                        " (walls, bodies and solids share one namespace)");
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

}  // namespace fsi::caseread
