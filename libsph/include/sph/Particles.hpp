#pragma once
/// \file Particles.hpp
/// Particle storage as a structure of arrays with named fields.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sph {

/// What a particle is. Written to output frames as the integer array `kind`.
enum class Kind : std::int32_t { Fluid = 0, Wall = 1, Structure = 2 };

/// Particles::group of the particles of wall w (CaseParams::walls) when
/// the wall is named: its loads are summed. -1 is an unnamed wall's, >= 0
/// a gate's.
constexpr std::int32_t loadedWallGroup(std::size_t w) { return -2 - static_cast<std::int32_t>(w); }
/// The wall of a group loadedWallGroup() gave; -1 for any other group.
constexpr std::int64_t loadedWallOf(std::int32_t group) { return group <= -2 ? -2 - group : -1; }

/// Structure of arrays; every field has size() entries. Walls and gates are
/// boundary particles (dynamic boundary): they carry density and pressure,
/// their motion is prescribed.
template <int D>
struct Particles {
  static constexpr int dim = D;

  std::array<std::vector<double>, D> x;  ///< position [m]
  std::array<std::vector<double>, D> v;  ///< velocity [m/s]
  /// Acceleration [m/s^2]: a fluid particle's from the last evaluation; a
  /// placed structure particle's over the last step (the generalized wall
  /// reads it); zero for walls and gates.
  std::array<std::vector<double>, D> a;
  std::vector<double> rho;         ///< density [kg/m^3]
  std::vector<double> drho;        ///< density rate [kg/m^3/s]
  std::vector<double> mass;        ///< [kg]
  std::vector<std::int32_t> kind;  ///< Kind as integer
  /// Walls: the gate's index, or loadedWallGroup(w) for the particles of
  /// a named [[wall]] w (whose loads are summed), else -1; structures: the
  /// body's index; fluid: -1.
  std::vector<std::int32_t> group;
  std::vector<std::int64_t> id;  ///< stable identifier, 0-based at creation
  /// Boundary particles: x_ghost - x, the offset to the mirror image of the
  /// particle through the wetted surface (modified dynamic boundary, mDBC);
  /// zero for fluid and for boundary particles without one.
  std::array<std::vector<double>, D> ghost;

  std::size_t size() const { return rho.size(); }

  /// Appends one particle at rest.
  void push(const std::array<double, D>& pos, double density, double m, Kind k,
            std::int32_t grp = -1, const std::array<double, D>& ghostOffset = {}) {
    for (int d = 0; d < D; ++d) {
      ghost[d].push_back(ghostOffset[d]);
      x[d].push_back(pos[d]);
      v[d].push_back(0.0);
      a[d].push_back(0.0);
    }
    rho.push_back(density);
    drho.push_back(0.0);
    mass.push_back(m);
    kind.push_back(static_cast<std::int32_t>(k));
    group.push_back(grp);
    id.push_back(static_cast<std::int64_t>(id.size()));
  }

  bool isFluid(std::size_t i) const { return kind[i] == static_cast<std::int32_t>(Kind::Fluid); }
  /// Has an mDBC ghost node (a boundary particle with a nonzero offset).
  bool hasGhost(std::size_t i) const {
    double g2 = 0.0;
    for (int d = 0; d < D; ++d) g2 += ghost[d][i] * ghost[d][i];
    return g2 > 0.0;
  }
  bool isStructure(std::size_t i) const {
    return kind[i] == static_cast<std::int32_t>(Kind::Structure);
  }
  /// A structure particle or a named wall's: the evaluation sums the
  /// fluid's force on it.
  bool isLoaded(std::size_t i) const {
    return isStructure(i) || (kind[i] == static_cast<std::int32_t>(Kind::Wall) && group[i] <= -2);
  }

  /// Applies f(name, field) to every field, by its name ("x0", "v1",
  /// "rho", "id", ...): the one list of the fields, which forEachField()
  /// (permutation, compaction, sizing) and the state's save and restore
  /// (Simulation::saveState) take, so that a new field is moved and saved
  /// with the others.
  template <class F>
  void forEachNamedField(F&& f) {
    static constexpr const char* kX[3] = {"x0", "x1", "x2"};
    static constexpr const char* kV[3] = {"v0", "v1", "v2"};
    static constexpr const char* kA[3] = {"a0", "a1", "a2"};
    static constexpr const char* kG[3] = {"ghost0", "ghost1", "ghost2"};
    for (int d = 0; d < D; ++d) {
      f(kX[d], x[d]);
      f(kV[d], v[d]);
      f(kA[d], a[d]);
      f(kG[d], ghost[d]);
    }
    f("rho", rho);
    f("drho", drho);
    f("mass", mass);
    f("kind", kind);
    f("group", group);
    f("id", id);
  }
  template <class F>
  void forEachNamedField(F&& f) const {
    const_cast<Particles*>(this)->forEachNamedField(
        [&f](const char* name, const auto& field) { f(name, field); });
  }

  /// Applies f(field) to every field (for permutation, compaction, sizing).
  template <class F>
  void forEachField(F&& f) {
    forEachNamedField([&f](const char*, auto& field) { f(field); });
  }

  /// Bytes held by the particle arrays.
  std::size_t bytes() const {
    std::size_t b = 0;
    const_cast<Particles*>(this)->forEachField(
        [&b](const auto& vec) { b += vec.capacity() * sizeof(vec[0]); });
    return b;
  }
};

}  // namespace sph
