#include "SolidSection.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fsi/Case.hpp>
#include <fsi/Error.hpp>

namespace fsi {

namespace {

class SolidReader : TomlReader {
 public:
  SolidReader(const std::string& file, int dim) : TomlReader(file) { dim_ = dim; }
  fsi::SolidSpec read(const Table& t, const sph::CaseParams& fluid,
                      std::vector<std::string>& names) const;
  std::vector<Table> solids(const Table& top) const { return entries(top, "solid"); }
  /// All solids must couple the same way (the coupler iterates them together).
 private:
  fsi::SolidMesh mesh(const Table& t) const;
  /// A group named at key `key` (entry `index` of an array) must exist.
  void checkGroup(const Table& t, std::string_view key, const toml::node& at, const std::string& g,
                  const fsi::SolidMesh& m) const;
};

void SolidReader::checkGroup(const Table& t, std::string_view key, const toml::node& at,
                             const std::string& g, const fsi::SolidMesh& m) const {
  if (!m.groups.count(g))
    failKey(at, t.keyOf(key),
            fmt::format("the mesh has no boundary group \"{}\" (its groups: {})", escaped(g),
                        m.groupList()));
}

fsi::SolidMesh SolidReader::mesh(const Table& t) const {
  const auto file = string(t, "mesh");
  const auto shape = choice(t, "shape");
  const int order = integerOr(t, "order");
  if (file && shape) failKey(*t.get("shape"), t.keyOf("shape"), "give mesh or shape, not both");
  if (!file && !shape) missing(t, "mesh", "a Gmsh file, or shape = \"plate\" / \"box\"");
  if (file) {
    for (const char* k : {"min", "max", "elements"}) forbid(t, k, "only allowed with shape");
    std::filesystem::path path(*file);
    if (path.is_relative()) path = std::filesystem::path(file_).parent_path() / path;
    try {
      return fsi::readGmshMesh(path.string(), dim_, order);
    } catch (const fsi::Error& e) {
      failKey(*t.get("mesh"), t.keyOf("mesh"), e.what());
    }
  }
  if ((*shape == 0) != (dim_ == 2))
    failKey(*t.get("shape"), t.keyOf("shape"),
            dim_ == 2 ? "in 2D the generated shape is \"plate\""
                      : "in 3D the generated shape is \"box\"");
  const sph::Box b = box(t);
  const auto n = requiredVector(t, "elements", static_cast<std::size_t>(dim_), perDimension(),
                                "elements along each axis");
  std::array<int, 3> ne{1, 1, 1};
  for (int d = 0; d < dim_; ++d) {
    if (!(n[d] >= 1.0 && n[d] <= 10000.0 && n[d] == std::floor(n[d])))
      failKey(*t.get("elements"), t.keyOf("elements"), "must be whole numbers in [1, 10000]");
    ne[d] = static_cast<int>(n[d]);
  }
  const fsi::Vec3 lo{b.min[0], b.min[1], dim_ == 3 ? b.min[2] : 0.0};
  const fsi::Vec3 hi{b.max[0], b.max[1], dim_ == 3 ? b.max[2] : 0.0};
  return dim_ == 2 ? fsi::plateMesh(lo, hi, ne[0], ne[1], order)
                   : fsi::boxMesh(lo, hi, ne[0], ne[1], ne[2], order);
}

fsi::SolidSpec SolidReader::read(const Table& t, const sph::CaseParams& fluid,
                                 std::vector<std::string>& names) const {
  checkKeys(t);
  fsi::SolidSpec s;
  fsi::SolidParams& p = s.solid;
  p.name = uniqueName(t, "names the solid's outputs and its PETSc options prefix", names, "name",
                      " (walls, bodies and solids share one namespace)");
  names.push_back(p.name);
  p.mesh = mesh(t);
  static constexpr fsi::MaterialParams::Model models[] = {
      fsi::MaterialParams::Model::NeoHookean, fsi::MaterialParams::Model::StVenantKirchhoff,
      fsi::MaterialParams::Model::Linear};
  p.material.model = models[choiceOr(t, "material")];
  p.material.youngs_modulus = requiredNumber(t, "youngs_modulus", "Young's modulus E [Pa]");
  p.material.poisson_ratio = requiredNumber(t, "poisson_ratio", "Poisson's ratio");
  p.material.density = requiredNumber(t, "density", "the solid's density [kg/m^3]");
  p.rayleigh_mass = numberOr(t, "rayleigh_mass");
  p.rayleigh_stiffness = numberOr(t, "rayleigh_stiffness");
  p.spectral_radius = numberOr(t, "spectral_radius");
  const auto g = fluid.gravityVector();
  p.gravity = {g[0], g[1], g[2]};
  const auto clamped = strings(t, "clamped");
  for (std::size_t k = 0; k < clamped.size(); ++k) {
    checkGroup(t, "clamped", *t.get("clamped")->as_array()->get(k), clamped[k], p.mesh);
    p.constraints.push_back({clamped[k], {0, 0, 0}, 0.0});
  }
  s.wetted = strings(t, "wetted");
  if (s.wetted.empty()) missing(t, "wetted", "the boundary groups the fluid touches");
  for (std::size_t k = 0; k < s.wetted.size(); ++k)
    checkGroup(t, "wetted", *t.get("wetted")->as_array()->get(k), s.wetted[k], p.mesh);
  s.layers = integerOr(t, "layers");
  static constexpr fsi::Coupling schemes[] = {fsi::Coupling::Explicit, fsi::Coupling::Aitken,
                                              fsi::Coupling::IqnIls};
  s.coupling = schemes[choiceOr(t, "coupling")];
  s.coupling_tolerance = numberOr(t, "coupling_tolerance");
  s.coupling_iterations = integerOr(t, "coupling_iterations");
  s.advance_every = integerOr(t, "advance_every");
  if (s.advance_every > 1 && s.coupling != fsi::Coupling::Explicit)
    fail(t.keyPos("advance_every"),
         fmt::format("key '{}': advance_every > 1 needs coupling = \"explicit\" (implicit "
                     "sub-iterations repeat every fluid step)",
                     t.keyOf("advance_every")));
  for (const Table& q : entries(t, "prescribed")) {
    checkKeys(q);
    const auto group = string(q, "group");
    if (!group) missing(q, "group", "the boundary group whose displacement is imposed");
    checkGroup(q, "group", *q.get("group"), *group, p.mesh);
    const auto u = requiredVector(q, "displacement", static_cast<std::size_t>(dim_), perDimension(),
                                  "the imposed displacement [m]");
    p.constraints.push_back({*group, {u[0], u[1], u[2]}, numberOr(q, "ramp_time")});
  }
  for (const Table& q : entries(t, "probe")) {
    checkKeys(q);
    std::vector<std::string> taken;
    for (const auto& other : s.probes) taken.push_back(other.name);
    const std::string pname = uniqueName(q, "names the probe's columns", taken, "probe name");
    const auto x = requiredVector(q, "position", static_cast<std::size_t>(dim_), perDimension(),
                                  "the probe's reference position [m]");
    if (!fsi::pointInMesh(p.mesh, {x[0], x[1], x[2]}))
      fail(q.keyPos("position"),
           fmt::format("key '{}': the probe '{}' lies outside the solid's mesh",
                       q.keyOf("position"), pname));
    s.probes.push_back({pname, {x[0], x[1], x[2]}});
  }
  try {
    fsi::validate(p);
  } catch (const fsi::Error& e) {
    fail(t.keyPos("name"), e.what());
  }
  return s;
}

}  // namespace

std::vector<fsi::SolidSpec> readSolids(const Table& top, const std::string& file, int dim,
                                       const sph::CaseParams& fluid,
                                       std::vector<std::string>& names) {
  SolidReader r(file, dim);
  std::vector<fsi::SolidSpec> out;
  const std::vector<Table> tables = r.solids(top);
  for (const Table& t : tables) out.push_back(r.read(t, fluid, names));
  // The solids' coupling agreeing is the whole case's check (fsi::checkCase).
  return out;
}

}  // namespace fsi
