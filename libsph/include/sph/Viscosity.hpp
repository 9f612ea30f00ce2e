#pragma once
/// \file Viscosity.hpp
/// Monaghan artificial viscosity, eqs. (6)-(7) of the seed paper (with the
/// dimensionally consistent 0.01 h^2 in the denominator of mu).

namespace sph {

/// Eq. (7): mu_IJ = h v_IJ.x_IJ / (x_IJ^2 + 0.01 h^2).
template <class Real>
inline Real avMu(Real h, Real vdotx, Real r2) {
  return h * vdotx / (r2 + Real(0.01) * h * h);
}

/// Eq. (6) from mu: Pi_IJ = (-Q2 c_IJ mu_IJ + Q1 mu_IJ^2) / rho_IJ when
/// v_IJ.x_IJ < 0, else 0. `cbar` and `rhobar` are the pair means; Q1 is the
/// quadratic coefficient, Q2 the linear one. Branch-free for vectorisation.
template <class Real>
inline Real avPi(Real q1, Real q2, Real mu, Real vdotx, Real cbar, Real rhobar) {
  const Real pi = (-q2 * cbar * mu + q1 * mu * mu) / rhobar;
  return vdotx < Real(0) ? pi : Real(0);
}

/// avPi with the reciprocal of rhobar given (the pair loops take it from a
/// division they share with the other quotients of the pair).
template <class Real>
inline Real avPiOver(Real q1, Real q2, Real mu, Real vdotx, Real cbar, Real invRhobar) {
  const Real pi = (-q2 * cbar * mu + q1 * mu * mu) * invRhobar;
  return vdotx < Real(0) ? pi : Real(0);
}

/// Eqs. (6)-(7) for one pair.
template <class Real>
inline Real artificialViscosity(Real q1, Real q2, Real h, Real vdotx, Real r2, Real cbar,
                                Real rhobar) {
  return avPi(q1, q2, avMu(h, vdotx, r2), vdotx, cbar, rhobar);
}

}  // namespace sph
