#pragma once
/// \file Kernel.hpp
/// Smoothing kernels with compact support 2h, templated on the dimension
/// and on the floating-point type of the evaluation (the pair loops use
/// float). Each kernel gives W(r) and the gradient factor F(r) = W'(r)/r, so
/// that grad_i W_ij = x_ij * F(r_ij). Both are written branch-free (selects)
/// so that the pair loops vectorise.
#include <numbers>

namespace sph {

/// Cubic B-spline (Monaghan & Lattanzio 1985, LS-DYNA's default kernel).
template <int D, class Real = double>
struct CubicSpline {
  static_assert(D == 2 || D == 3);
  /// Normalisation sigma_D / h^D: 10/(7 pi) in 2D, 1/pi in 3D.
  static constexpr double sigma = D == 2 ? 10.0 / (7.0 * std::numbers::pi) : 1.0 / std::numbers::pi;

  Real h = 1;
  Real inv_h = 1;
  Real w_norm = 1;     ///< sigma / h^D
  Real grad_norm = 1;  ///< sigma / h^(D+2)

  CubicSpline() = default;
  explicit CubicSpline(double h_) : h(Real(h_)), inv_h(Real(1.0 / h_)) {
    const double hd = D == 2 ? h_ * h_ : h_ * h_ * h_;
    w_norm = Real(sigma / hd);
    grad_norm = Real(sigma / (hd * h_ * h_));
  }
  Real support() const { return 2 * h; }

  Real W(Real r) const {
    const Real q = r * inv_h;
    const Real t = Real(2) - q;
    const Real inner = Real(1) - Real(1.5) * q * q + Real(0.75) * q * q * q;
    const Real outer = Real(0.25) * t * t * t;
    const Real v = q < Real(1) ? inner : outer;
    return q < Real(2) ? w_norm * v : Real(0);
  }
  /// F(r) = W'(r)/r; finite at r = 0. Requires r > 0 for q >= 1.
  Real F(Real r) const {
    const Real q = r * inv_h;
    const Real t = Real(2) - q;
    const Real inner = Real(-3) + Real(2.25) * q;
    const Real outer = Real(-0.75) * t * t / q;
    const Real v = q < Real(1) ? inner : outer;
    return q < Real(2) ? grad_norm * v : Real(0);
  }
};

/// Wendland C2 (Wendland 1995), in the (1 - q/2)^4 (2q + 1) form with support 2h.
template <int D, class Real = double>
struct WendlandC2 {
  static_assert(D == 2 || D == 3);
  /// 7/(4 pi) in 2D, 21/(16 pi) in 3D.
  static constexpr double sigma =
      D == 2 ? 7.0 / (4.0 * std::numbers::pi) : 21.0 / (16.0 * std::numbers::pi);

  Real h = 1;
  Real inv_h = 1;
  Real w_norm = 1;
  Real grad_norm = 1;  ///< -5 sigma / h^(D+2)

  WendlandC2() = default;
  explicit WendlandC2(double h_) : h(Real(h_)), inv_h(Real(1.0 / h_)) {
    const double hd = D == 2 ? h_ * h_ : h_ * h_ * h_;
    w_norm = Real(sigma / hd);
    grad_norm = Real(-5.0 * sigma / (hd * h_ * h_));
  }
  Real support() const { return 2 * h; }

  Real W(Real r) const {
    const Real q = r * inv_h;
    const Real t = Real(1) - Real(0.5) * q;
    const Real t2 = t * t;
    return q < Real(2) ? w_norm * t2 * t2 * (Real(2) * q + Real(1)) : Real(0);
  }
  Real F(Real r) const {
    const Real q = r * inv_h;
    const Real t = Real(1) - Real(0.5) * q;
    return q < Real(2) ? grad_norm * t * t * t : Real(0);
  }
};

}  // namespace sph
