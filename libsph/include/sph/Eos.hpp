#pragma once
/// \file Eos.hpp
/// Murnaghan equation of state, eq. (1) of the seed paper, and the sound-speed
/// rule of eq. (2).
#include <cmath>
#include <sph/Error.hpp>
#include <sph/Params.hpp>

namespace sph {

struct Murnaghan {
  double rho0 = 1000.0;
  double k0 = 0.0;
  double gamma = 7.0;

  /// Eq. (1): p = k0 ((rho/rho0)^gamma - 1).
  double pressure(double rho) const {
    if (gamma == 7.0) return pressure7(rho);
    return k0 * (std::pow(rho / rho0, gamma) - 1.0);
  }
  /// pressure() for gamma = 7 (the usual case), without pow: r^7 = r^6 r.
  double pressure7(double rho) const {
    const double r = rho / rho0;
    const double r2 = r * r;
    return k0 * (r2 * r2 * r2 * r - 1.0);
  }
  /// Inverse of eq. (1): rho = rho0 (1 + p/k0)^(1/gamma).
  double density(double p) const { return rho0 * std::pow(1.0 + p / k0, 1.0 / gamma); }
  /// c = sqrt(dp/drho) = c0 (rho/rho0)^((gamma-1)/2).
  double soundSpeed(double rho) const {
    if (gamma == 7.0) return soundSpeed7(rho, c0());
    return c0() * std::pow(rho / rho0, 0.5 * (gamma - 1.0));
  }
  /// soundSpeed() for gamma = 7, with c0() given (a loop's constant).
  double soundSpeed7(double rho, double c0v) const {
    const double r = rho / rho0;
    return c0v * r * r * r;
  }
  /// Eq. (2): c0 = sqrt(gamma k0 / rho0).
  double c0() const { return std::sqrt(gamma * k0 / rho0); }
};

/// Builds the EOS from the fluid parameters: exactly one of c0, k0 or an
/// expected v_max (then c0 = 10 v_max) must be given.
inline Murnaghan makeEos(const FluidParams& f) {
  const int given = int(f.sound.c0.has_value()) + int(f.sound.k0.has_value()) +
                    int(f.sound.max_velocity.has_value());
  if (given != 1) throw Error("fluid: give exactly one of sound_speed, bulk_modulus, max_velocity");
  Murnaghan e{f.rho0, 0.0, f.gamma};
  if (f.sound.k0) {
    e.k0 = *f.sound.k0;
    return e;
  }
  const double c0 = f.sound.c0 ? *f.sound.c0 : 10.0 * *f.sound.max_velocity;
  e.k0 = f.rho0 * c0 * c0 / f.gamma;
  return e;
}

}  // namespace sph
