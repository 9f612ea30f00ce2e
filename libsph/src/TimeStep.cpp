// Time-step control: the limits of eq. (8) and the viscous limit, from the
// extremes of the last rate evaluation.
#include "TimeStep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sph {

double DtLimits::dt() const { return std::min({sound, force, viscous, cap}); }

const char* DtLimits::limiting() const {
  const double m = dt();
  if (m == sound) return "sound speed (CFL)";
  if (m == force) return "force";
  if (m == viscous) return "viscosity";
  return "max_dt";
}

namespace detail {

DtLimits timeStepLimits(const CaseParams& params, double h, double cmax, double mumax,
                        double amax2) {
  DtLimits L;
  const double cfl = params.numerics.cfl;
  const double inf = std::numeric_limits<double>::infinity();
  L.sound = cfl * h / (cmax + mumax);
  L.force = amax2 > 0.0 ? cfl * std::sqrt(h / std::sqrt(amax2)) : inf;
  const double nu = params.fluid.viscosity / params.fluid.rho0;
  L.viscous = nu > 0.0 ? 0.125 * h * h / nu : inf;
  L.cap = params.numerics.max_dt > 0.0 ? params.numerics.max_dt : inf;
  return L;
}

}  // namespace detail
}  // namespace sph
