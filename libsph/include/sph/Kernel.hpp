#pragma once
/// \file Kernel.hpp
/// Smoothing kernels with compact support 2h, templated on the dimension.
/// Each kernel gives W(r) and the gradient factor F(r) = W'(r)/r, so that
/// grad_i W_ij = x_ij * F(r_ij). Both are written branch-free (selects) so
/// that the pair loops vectorise.
#include <numbers>

namespace sph {

/// Cubic B-spline (Monaghan & Lattanzio 1985, LS-DYNA's default kernel).
template <int D>
struct CubicSpline {
  static_assert(D == 2 || D == 3);
  /// Normalisation sigma_D / h^D: 10/(7 pi) in 2D, 1/pi in 3D.
  static constexpr double sigma = D == 2 ? 10.0 / (7.0 * std::numbers::pi) : 1.0 / std::numbers::pi;

  double h = 1.0;
  double inv_h = 1.0;
  double w_norm = 1.0;     ///< sigma / h^D
  double grad_norm = 1.0;  ///< sigma / h^(D+2)

  CubicSpline() = default;
  explicit CubicSpline(double h_) : h(h_), inv_h(1.0 / h_) {
    double hd = D == 2 ? h * h : h * h * h;
    w_norm = sigma / hd;
    grad_norm = w_norm / (h * h);
  }
  double support() const { return 2.0 * h; }

  double W(double r) const {
    const double q = r * inv_h;
    const double t = 2.0 - q;
    const double inner = 1.0 - 1.5 * q * q + 0.75 * q * q * q;
    const double outer = 0.25 * t * t * t;
    const double v = q < 1.0 ? inner : outer;
    return q < 2.0 ? w_norm * v : 0.0;
  }
  /// F(r) = W'(r)/r; finite at r = 0. Requires r > 0 for q >= 1.
  double F(double r) const {
    const double q = r * inv_h;
    const double t = 2.0 - q;
    const double inner = -3.0 + 2.25 * q;
    const double outer = -0.75 * t * t / q;
    const double v = q < 1.0 ? inner : outer;
    return q < 2.0 ? grad_norm * v : 0.0;
  }
};

/// Wendland C2 (Wendland 1995), in the (1 - q/2)^4 (2q + 1) form with support 2h.
template <int D>
struct WendlandC2 {
  static_assert(D == 2 || D == 3);
  /// 7/(4 pi) in 2D, 21/(16 pi) in 3D.
  static constexpr double sigma =
      D == 2 ? 7.0 / (4.0 * std::numbers::pi) : 21.0 / (16.0 * std::numbers::pi);

  double h = 1.0;
  double inv_h = 1.0;
  double w_norm = 1.0;
  double grad_norm = 1.0;  ///< -5 sigma / h^(D+2)

  WendlandC2() = default;
  explicit WendlandC2(double h_) : h(h_), inv_h(1.0 / h_) {
    double hd = D == 2 ? h * h : h * h * h;
    w_norm = sigma / hd;
    grad_norm = -5.0 * w_norm / (h * h);
  }
  double support() const { return 2.0 * h; }

  double W(double r) const {
    const double q = r * inv_h;
    const double t = 1.0 - 0.5 * q;
    const double t2 = t * t;
    return q < 2.0 ? w_norm * t2 * t2 * (2.0 * q + 1.0) : 0.0;
  }
  double F(double r) const {
    const double q = r * inv_h;
    const double t = 1.0 - 0.5 * q;
    return q < 2.0 ? grad_norm * t * t * t : 0.0;
  }
};

}  // namespace sph
