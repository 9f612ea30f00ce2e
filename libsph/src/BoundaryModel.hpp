#pragma once
/// \file BoundaryModel.hpp
/// The boundary models: what a step does to the wall, gate and structure
/// particles' densities besides the pair sums every particle takes part in.
///
/// - Dynamic (Crespo et al. 2007): a boundary particle's density follows
///   the continuity equation like the fluid's, clamped below at rho0 (a
///   wall does not pull on the water); nothing is done before an evaluation.
/// - Modified dynamic, mDBC (English et al. 2022): a boundary particle with
///   a ghost offset takes the density of the fluid around its ghost node,
///   set before every full rate evaluation; its continuity rate is unused.
///   Particles without a ghost offset behave as dynamic ones.
#include <cstdint>
#include <memory>
#include <sph/NeighborGrid.hpp>
#include <sph/Params.hpp>
#include <sph/Particles.hpp>
#include <vector>

namespace sph::detail {

template <int D>
class BoundaryModel {
 public:
  /// The model numerics.boundary names.
  static std::unique_ptr<BoundaryModel> make(const CaseParams& params, double h, double rho0);
  virtual ~BoundaryModel() = default;

  /// Before each full rate evaluation (the particles sorted by cell): sets
  /// the boundary densities the model imposes.
  virtual void beforeEvaluation(Particles<D>& P, const CellGrid<D>& grid) = 0;

  /// Whether beforeEvaluation() sets the densities of the boundary
  /// particles with a ghost node (Particles::hasGhost()): the integrator
  /// then leaves theirs as they are, and advances every other boundary
  /// particle's by its continuity rate (clamped below at rho0).
  bool setsGhostDensities() const { return setsGhostDensities_; }

  virtual std::size_t bytes() const { return 0; }

 protected:
  explicit BoundaryModel(bool setsGhostDensities) : setsGhostDensities_(setsGhostDensities) {}

 private:
  bool setsGhostDensities_;
};

}  // namespace sph::detail
