#pragma once
/// \file NodalLoads.hpp
/// The fluid's loads on a rigid body as nodal forces on a user's structural
/// mesh of it (StructuralMesh: held fixed, or riding with the body), for
/// another structural code, and their export as a CalculiX input fragment.
///
/// Each interface particle of the body is tied to the nodes of its nearest
/// facet of the mesh's boundary surface, in the reference configuration
/// (SurfaceMesh's FacetLoadTie: the force at the particle's projection on
/// the facet, plus the couple of that move as normal forces on the same
/// nodes), so the nodal forces sum to the fluid's force on the body and
/// their moment about any point is the fluid's moment, to round-off, and
/// only the wetted facets' nodes receive loads. Forces are in the body's axes (the
/// world's at t = 0; the same for a fixed body), on the reference mesh,
/// and averaged over each output interval like the body's loads file.
#include <array>
#include <fsi/Coupler.hpp>
#include <fsi/StructuralMesh.hpp>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace fsi {

struct FacetLoadTie;  // libfsi/src/mesh/SurfaceMesh.hpp

class NodalLoads {
 public:
  /// points: the body's interface points at t = 0; dp, layers: the
  /// particles' spacing and layers (a particle farther than (layers + 1) dp
  /// from the mesh's surface means the mesh is not the body's: an error).
  NodalLoads(const StructuralMesh& mesh, const std::vector<Vec3>& points, double dp, int layers,
             const std::string& who);
  ~NodalLoads();
  NodalLoads(NodalLoads&&) noexcept;

  /// The surface nodes that receive loads (indices into the mesh's nodes).
  const std::vector<std::size_t>& nodes() const { return nodes_; }
  /// Adds one step's loads (the fluid's forces on the body's points, and
  /// their resultant about the centre of mass), held over dt, the body at
  /// orientation q (w, x, y, z).
  void add(const InterfaceLoads& loads, const BodyLoads& total, const std::array<double, 4>& q,
           double dt);
  double span() const { return span_; }
  /// The mean since the last reset(): per node dim() components, and the
  /// body's resultant force and moment about its centre of mass (6), in
  /// its axes.
  void mean(std::vector<double>& nodal, std::array<double, 6>& total) const;
  void reset();
  /// The sums since the last reset() as numbers, and back (a checkpoint).
  std::vector<double> sums() const;
  void setSums(const std::vector<double>& s);

 private:
  int dim_;
  std::vector<std::size_t> nodes_;
  std::vector<FacetLoadTie> ties_;  ///< per interface point (nodes by their place in nodes_)
  std::vector<double> impulse_;
  std::vector<Vec3> scratch_;  ///< one step's nodal forces
  std::array<double, 6> totalImpulse_{};
  double span_ = 0.0;
};

/// Writes a CalculiX input fragment of a nodal load history: ids, the
/// nodes' numbers; times and rows (per time, per node dim components).
/// With `at` >= 0, the row nearest time `at` as plain *CLOAD lines (for a
/// *STATIC step); else one *AMPLITUDE (TIME=TOTAL TIME) per node and
/// direction and *CLOAD lines of unit magnitude referring to them (for a
/// *DYNAMIC or *STATIC step over the run's times). Components that are
/// zero throughout are left out.
void writeCalculixLoads(std::ostream& out, int dim, const std::vector<std::int64_t>& ids,
                        const std::vector<double>& times,
                        const std::vector<std::vector<double>>& rows, double at,
                        const std::string& comment);

}  // namespace fsi
