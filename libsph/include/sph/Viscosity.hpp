#pragma once
/// \file Viscosity.hpp
/// Monaghan artificial viscosity, eqs. (6)-(7) of the seed paper (with the
/// dimensionally consistent 0.01 h^2 in the denominator of mu).

namespace sph {

/// Eq. (7): mu_IJ = h v_IJ.x_IJ / (x_IJ^2 + 0.01 h^2).
inline double avMu(double h, double vdotx, double r2) { return h * vdotx / (r2 + 0.01 * h * h); }

/// Eq. (6) from mu: Pi_IJ = (-Q2 c_IJ mu_IJ + Q1 mu_IJ^2) / rho_IJ when
/// v_IJ.x_IJ < 0, else 0. `cbar` and `rhobar` are the pair means; Q1 is the
/// quadratic coefficient, Q2 the linear one. Branch-free for vectorisation.
inline double avPi(double q1, double q2, double mu, double vdotx, double cbar, double rhobar) {
  const double pi = (-q2 * cbar * mu + q1 * mu * mu) / rhobar;
  return vdotx < 0.0 ? pi : 0.0;
}

/// Eqs. (6)-(7) for one pair.
inline double artificialViscosity(double q1, double q2, double h, double vdotx, double r2,
                                  double cbar, double rhobar) {
  return avPi(q1, q2, avMu(h, vdotx, r2), vdotx, cbar, rhobar);
}

}  // namespace sph
