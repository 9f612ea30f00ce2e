#pragma once
/// \file ElasticStructure.hpp
/// An elastic solid as a coupled structure.
///
/// Its interface points are the fluid's lattice sites (spacing dp) inside
/// the solid's mesh within `layers` spacings of its wetted surface, each
/// bound to the element holding it and its reference coordinates xi there.
///  - Motion, consistent: a point's position and velocity are the element's
///    interpolation sum_a N_a(xi) (X_a + u_a), sum_a N_a(xi) v_a. The
///    point's reference position is defined as sum_a N_a(xi) X_a, so rigid
///    translations and rotations of the nodes move the points rigidly, to
///    round-off.
///  - Loads, conservative: node a receives f_a = sum_k N_a(xi_k) f_k, the
///    transpose of the motion map. Since sum_a N_a = 1 the total force is
///    kept, and since the points sit at sum_a N_a x_a the total moment about
///    any point is kept too, both to round-off.
#include <fsi/Coupling.hpp>
#include <fsi/ElasticSolid.hpp>
#include <fsi/Structure.hpp>
#include <limits>
#include <string>
#include <vector>

namespace fsi {

/// A named point of a solid whose displacement and velocity go to the
/// probes file.
struct SolidProbe {
  std::string name;
  Vec3 position{};  ///< reference position [m]
};

/// An elastic solid of a case: the solid, the groups of its surface the
/// fluid wets, and its probes.
struct SolidSpec {
  SolidParams solid;
  std::vector<std::string> wetted;
  int layers = 3;  ///< interface particle layers under the wetted surface
  std::vector<SolidProbe> probes;
  /// Time coupling with the fluid (Coupler.hpp): explicit staggered, or
  /// implicit sub-iterations relaxed by Aitken or IQN-ILS. The coupler
  /// takes the scheme, tolerance and iteration cap of its solids (the case
  /// reader makes them agree).
  Coupling coupling = Coupling::Explicit;
  double coupling_tolerance = 1e-4;
  int coupling_iterations = 20;
  /// Explicit coupling: the solid advances once per `advance_every` fluid
  /// steps (the fluid sub-cycles), under the loads averaged over the last
  /// such window, its interface moving linearly in time in between.
  int advance_every = 1;
};

class ElasticStructure final : public Structure {
 public:
  /// dp: the fluid's particle spacing; dim: the case's dimension.
  ElasticStructure(const SolidSpec& spec, double dp);

  const std::string& name() const override { return solid_.params().name; }
  const std::vector<Vec3>& referencePoints() const override { return points_; }
  const std::vector<Vec3>& referenceGhosts() const override { return ghosts_; }
  void interfaceState(InterfaceState& out) const override;
  /// Maps the forces conservatively onto the nodes (nodalForces()).
  void setLoads(const InterfaceLoads& loads) override;
  void advance(double dt) override { solid_.advance(dt); }
  double time() const override { return solid_.time(); }
  /// Generalized-alpha is implicit and unconditionally stable.
  double stableDt() const override { return std::numeric_limits<double>::infinity(); }
  /// The centroid of the mesh's nodes in the reference configuration.
  Vec3 loadReference() const override { return centroid_; }
  State saveState() const override { return solid_.saveState(); }
  void restoreState(const State& s) override { solid_.restoreState(s); }
  bool covers(const Vec3& x) const override;

  const ElasticSolid& solid() const { return solid_; }
  ElasticSolid& solid() { return solid_; }
  const std::vector<double>& nodalForces() const { return nodal_; }
  const SolidSpec& spec() const { return spec_; }
  /// Probe k's displacement and velocity now.
  void probe(std::size_t k, Vec3& u, Vec3& v) const;

 private:
  struct Binding {
    std::size_t element = std::numeric_limits<std::size_t>::max();  ///< max: none
    Vec3 xi{};
    std::vector<double> N;  ///< the element's shape functions at xi (fixed: xi is)
  };
  /// Binds reference point x to the element holding it; false if none.
  bool bind(const Vec3& x, Binding& b) const;
  Vec3 interpolate(const Binding& b, const std::vector<double>& field, bool addReference) const;

  SolidSpec spec_;
  ElasticSolid solid_;
  std::vector<Vec3> points_, ghosts_;
  std::vector<Binding> pointBind_, ghostBind_, probeBind_;
  std::vector<double> nodal_;
  Vec3 centroid_{};
};

}  // namespace fsi
