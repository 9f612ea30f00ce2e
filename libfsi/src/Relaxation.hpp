#pragma once
/// \file Relaxation.hpp
/// Relaxation of a fixed-point iteration x = S(F(x)) of implicit coupling
/// (internal to libfsi): Aitken's dynamic factor and IQN-ILS.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <deque>
#include <fsi/Coupling.hpp>
#include <fsi/StateBag.hpp>
#include <string>
#include <utility>
#include <vector>

namespace fsi::detail {

/// IQN-ILS (Degroote, Bathe & Vierendeels 2009): the interface motion's
/// fixed point x = S(F(x)) solved by a least-squares quasi-Newton update
/// built from the differences of residuals (V) and of structure outputs
/// (W) of this step's iterations and, reused, of the last `reuse` steps'.
struct IqnIls {
  static constexpr std::size_t kReuse = 8;  ///< steps whose columns are kept
  std::deque<std::pair<std::vector<std::vector<double>>, std::vector<std::vector<double>>>> past;
  std::vector<std::vector<double>> V, W;  ///< this step's columns
  std::vector<double> rPrev, xtPrev;

  void beginStep() {
    V.clear();
    W.clear();
    rPrev.clear();
    xtPrev.clear();
  }
  void endStep() {
    if (V.empty()) return;
    past.emplace_front(V, W);
    while (past.size() > kReuse) past.pop_back();
  }
  /// The next iterate from x (this iterate), xt = S(F(x)) and r = xt - x;
  /// false when there are no columns yet (the caller relaxes instead).
  bool update(const std::vector<double>& xt, const std::vector<double>& r,
              std::vector<double>& next) {
    if (!rPrev.empty()) {
      std::vector<double> dr(r.size()), dx(r.size());
      for (std::size_t i = 0; i < r.size(); ++i) {
        dr[i] = r[i] - rPrev[i];
        dx[i] = xt[i] - xtPrev[i];
      }
      V.insert(V.begin(), dr);
      W.insert(W.begin(), dx);
    }
    rPrev = r;
    xtPrev = xt;
    std::vector<const std::vector<double>*> v, w;
    for (std::size_t k = 0; k < V.size(); ++k) v.push_back(&V[k]), w.push_back(&W[k]);
    for (const auto& [pv, pw] : past)
      for (std::size_t k = 0; k < pv.size(); ++k) v.push_back(&pv[k]), w.push_back(&pw[k]);
    if (v.empty()) return false;
    const auto n = static_cast<Eigen::Index>(r.size());
    const auto m = static_cast<Eigen::Index>(std::min<std::size_t>(v.size(), r.size()));
    Eigen::MatrixXd A(n, m);
    for (Eigen::Index k = 0; k < m; ++k)
      A.col(k) = Eigen::Map<const Eigen::VectorXd>(v[static_cast<std::size_t>(k)]->data(), n);
    const Eigen::Map<const Eigen::VectorXd> rv(r.data(), n);
    // Least squares min |V c + r| by QR with column pivoting; columns
    // (nearly) dependent on the others are dropped by its threshold.
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    qr.setThreshold(1e-10);
    const Eigen::VectorXd c = qr.solve(-rv);
    next = xt;
    for (Eigen::Index k = 0; k < m; ++k)
      for (std::size_t i = 0; i < next.size(); ++i)
        next[i] += c[k] * (*w[static_cast<std::size_t>(k)])[i];
    return true;
  }
};

/// The reused IQN-ILS columns into a checkpoint under `prefix`, and back.
inline void saveReuse(const IqnIls& r, StateBag& bag, const std::string& prefix) {
  bag.putInt(prefix + "steps", static_cast<std::int64_t>(r.past.size()));
  for (std::size_t i = 0; i < r.past.size(); ++i) {
    const auto& [V, W] = r.past[i];
    const std::string p = prefix + std::to_string(i) + "/";
    const std::size_t n = V.empty() ? 0 : V.front().size();
    bag.putInts(p + "shape", {static_cast<std::int64_t>(V.size()), static_cast<std::int64_t>(n)});
    std::vector<double> v, w;
    for (std::size_t c = 0; c < V.size(); ++c) {
      v.insert(v.end(), V[c].begin(), V[c].end());
      w.insert(w.end(), W[c].begin(), W[c].end());
    }
    bag.put(p + "V", std::move(v));
    bag.put(p + "W", std::move(w));
  }
}

inline void loadReuse(IqnIls& r, const StateBag& bag, const std::string& prefix) {
  r.past.clear();
  const std::int64_t steps = bag.int1(prefix + "steps");
  for (std::int64_t i = 0; i < steps; ++i) {
    const std::string p = prefix + std::to_string(i) + "/";
    const auto& shape = bag.integers(p + "shape", 2);
    const auto m = static_cast<std::size_t>(shape[0]), len = static_cast<std::size_t>(shape[1]);
    const auto& v = bag.real(p + "V", m * len);
    const auto& w = bag.real(p + "W", m * len);
    std::vector<std::vector<double>> V(m), W(m);
    for (std::size_t c = 0; c < m; ++c) {
      V[c].assign(v.begin() + static_cast<long>(c * len),
                  v.begin() + static_cast<long>((c + 1) * len));
      W[c].assign(w.begin() + static_cast<long>(c * len),
                  w.begin() + static_cast<long>((c + 1) * len));
    }
    r.past.emplace_back(std::move(V), std::move(W));
  }
}

/// Aitken's dynamic factor from the last two residuals r and rPrev and the
/// last factor (Kuettler & Wall 2008), clamped to [-2, 2]; unchanged when
/// the residuals do not differ.
inline double aitkenFactor(double omega, const std::vector<double>& r,
                           const std::vector<double>& rPrev) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double d = r[i] - rPrev[i];
    num += rPrev[i] * d;
    den += d * d;
  }
  return den > 0.0 ? std::clamp(-omega * num / den, -2.0, 2.0) : omega;
}

/// One relaxation of the iterate x towards xt = S(F(x)), r = xt - x, at
/// sub-iteration `iteration` (1-based) of a step: IQN-ILS's update where it
/// has columns; else Aitken's dynamic factor (its first iteration of a step
/// restarts from |omega| clamped to [0.05, 0.5]), or a constant 0.5.
inline void relax(bool iqnIls, bool aitken, int iteration, double& omega, IqnIls& iqn,
                  std::vector<double>& x, const std::vector<double>& xt,
                  const std::vector<double>& r) {
  std::vector<double> next;
  if (iqnIls && iqn.update(xt, r, next)) {
    x.swap(next);
    return;
  }
  if (aitken)
    omega =
        iteration > 1 ? aitkenFactor(omega, r, iqn.rPrev) : std::clamp(std::abs(omega), 0.05, 0.5);
  const double w = aitken ? omega : 0.5;
  if (aitken) iqn.rPrev = r;
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += w * r[i];
}

/// The one implicit-coupling loop's test and update, for the coupler's
/// solids and an external code's interface alike: with x the interface
/// motion the fluid is given (per point: D position or displacement
/// components, then D velocity components), xt = S(F(x)) what the
/// structures answer the fluid's loads with, and `reference` the points'
/// reference positions (D per point; zero where x holds displacements),
/// the iteration has converged when the positions' residual |xt - x| is
/// within `tolerance` of the interface's displacement |xt - reference|
/// (floor: 1e-9 m per position component). Otherwise x is relaxed towards
/// xt (Aitken or IQN-ILS: relax()).
struct FixedPoint {
  Coupling scheme = Coupling::Explicit;
  double tolerance = 1e-4;
  int max_iterations = 20;
  double omega = 0.5;  ///< Aitken's factor, carried from step to step
  IqnIls iqn;
  double residual = 0.0;  ///< the last test's relative residual

  void beginStep() { iqn.beginStep(); }
  void endStep() { iqn.endStep(); }
  /// After sub-iteration `iteration` (1-based) of a step: true when it is
  /// the last (converged, or the cap reached; `converged` says which),
  /// else x becomes the next iterate.
  bool finished(int iteration, std::size_t D, const std::vector<double>& reference,
                std::vector<double>& x, const std::vector<double>& xt, bool& converged) {
    std::vector<double> r(x.size());
    double rn = 0.0, un = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) r[i] = xt[i] - x[i];
    for (std::size_t j = 0; j < reference.size(); ++j) {
      const std::size_t i = (j / D) * 2 * D + j % D;  // position entries of point j / D
      rn += r[i] * r[i];
      un += (xt[i] - reference[j]) * (xt[i] - reference[j]);
    }
    const double floor2 = 1e-18 * static_cast<double>(reference.size());
    residual = std::sqrt(rn / std::max(un, floor2));
    converged = rn <= tolerance * tolerance * std::max(un, floor2);
    if (converged || iteration >= max_iterations) return true;
    relax(scheme == Coupling::IqnIls, scheme == Coupling::Aitken, iteration, omega, iqn, x, xt, r);
    return false;
  }
};

}  // namespace fsi::detail
