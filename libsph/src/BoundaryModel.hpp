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
/// - Generalized wall (Adami, Hu & Adams 2012): every boundary particle's
///   pressure is extrapolated from its fluid neighbours with the
///   hydrostatic and inertial term, p_w = [sum_f p_f W_wf + (g - a_w) .
///   sum_f rho_f (x_w - x_f) W_wf] / sum_f W_wf (a_w its acceleration,
///   Particles::a), never below 0, and its density is the EOS's for p_w;
///   set before every full rate evaluation; its continuity rate is unused.
#include <cstdint>
#include <memory>
#include <sph/Eos.hpp>
#include <sph/NeighborGrid.hpp>
#include <sph/Params.hpp>
#include <sph/Particles.hpp>
#include <vector>

namespace sph::detail {

template <int D>
class BoundaryModel {
 public:
  /// The model numerics.boundary names.
  static std::unique_ptr<BoundaryModel> make(const CaseParams& params, double h,
                                             const Murnaghan& eos);
  virtual ~BoundaryModel() = default;

  /// Before each full rate evaluation (the particles sorted by cell): sets
  /// the boundary densities the model imposes.
  virtual void beforeEvaluation(Particles<D>& P, const CellGrid<D>& grid) = 0;

  /// Which boundary particles' densities beforeEvaluation() sets: none
  /// (the dynamic boundary), those with a ghost node (Particles::hasGhost(),
  /// mDBC) or all. The integrator leaves those as they are and advances
  /// every other boundary particle's by its continuity rate (clamped below
  /// at rho0).
  enum class Sets { None, Ghosts, All };
  Sets sets() const { return sets_; }

  virtual std::size_t bytes() const { return 0; }

 protected:
  explicit BoundaryModel(Sets sets) : sets_(sets) {}

 private:
  Sets sets_;
};

}  // namespace sph::detail
