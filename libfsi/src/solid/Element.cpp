#include "Element.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fsi::fe {

namespace {

bool isSimplex(ElementType t) {
  return t == ElementType::Tri3 || t == ElementType::Tri6 || t == ElementType::Tet4 ||
         t == ElementType::Tet10;
}

// 1D Lagrange basis on {-1, 1} (order 1) or {-1, 0, 1} (order 2); index i
// is the node's coordinate + 1 (order 2) or (coordinate + 1) / 2 (order 1).
void lagrange1d(int order, double x, int i, double& v, double& d) {
  if (order == 1) {
    const double s = i == 0 ? -1.0 : 1.0;
    v = 0.5 * (1.0 + s * x);
    d = 0.5 * s;
    return;
  }
  switch (i) {
    case 0:
      v = 0.5 * x * (x - 1.0);
      d = x - 0.5;
      return;
    case 1:
      v = 1.0 - x * x;
      d = -2.0 * x;
      return;
    default:
      v = 0.5 * x * (x + 1.0);
      d = x + 0.5;
      return;
  }
}

std::vector<Vec3> makeReferenceNodes(ElementType t) {
  switch (t) {
    case ElementType::Tri3:
      return {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    case ElementType::Tri6:
      return {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, 0, 0}, {0.5, 0.5, 0}, {0, 0.5, 0}};
    case ElementType::Quad4:
      return {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    case ElementType::Quad9:
      return {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0},  {-1, 1, 0}, {0, -1, 0},
              {1, 0, 0},   {0, 1, 0},  {-1, 0, 0}, {0, 0, 0}};
    case ElementType::Tet4:
      return {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    case ElementType::Tet10:
      return {{0, 0, 0},     {1, 0, 0},   {0, 1, 0},   {0, 0, 1},     {0.5, 0, 0},
              {0.5, 0.5, 0}, {0, 0.5, 0}, {0, 0, 0.5}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    case ElementType::Hex8:
      return {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
              {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
    case ElementType::Hex27:
      return {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1},  {-1, 1, -1}, {-1, -1, 1}, {1, -1, 1},
              {1, 1, 1},    {-1, 1, 1},  {0, -1, -1}, {1, 0, -1},  {0, 1, -1},  {-1, 0, -1},
              {0, -1, 1},   {1, 0, 1},   {0, 1, 1},   {-1, 0, 1},  {-1, -1, 0}, {1, -1, 0},
              {1, 1, 0},    {-1, 1, 0},  {-1, 0, 0},  {1, 0, 0},   {0, -1, 0},  {0, 1, 0},
              {0, 0, -1},   {0, 0, 1},   {0, 0, 0}};
  }
  return {};
}

// Gauss-Legendre points and weights on [-1, 1] (Newton on P_n).
void gauss(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(static_cast<std::size_t>(n), 0.0);
  w.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), pp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p1 = 1.0, p2 = 0.0;
      for (int k = 1; k <= n; ++k) {
        const double p3 = p2;
        p2 = p1;
        p1 = ((2.0 * k - 1.0) * z * p2 - (k - 1.0) * p3) / k;
      }
      pp = n * (z * p1 - p2) / (z * z - 1.0);
      const double dz = p1 / pp;
      z -= dz;
      if (std::abs(dz) < 1e-15) break;
    }
    x[static_cast<std::size_t>(i)] = z;
    w[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - z * z) * pp * pp);
  }
}

std::vector<QuadraturePoint> makeQuadrature(ElementType t) {
  const int dim = elementDim(t);
  const int order = elementOrder(t);
  std::vector<QuadraturePoint> q;
  std::vector<double> x, w;
  if (!isSimplex(t)) {
    gauss(order + 1, x, w);  // exact to degree 2*order+1 per direction
    const std::size_t n = x.size();
    if (dim == 2) {
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) q.push_back({{x[i], x[j], 0.0}, w[i] * w[j]});
    } else {
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j)
          for (std::size_t k = 0; k < n; ++k) q.push_back({{x[i], x[j], x[k]}, w[i] * w[j] * w[k]});
    }
    return q;
  }
  // Collapsed Gauss: (a, b[, c]) in [0,1]^dim onto the simplex.
  gauss(order + 2, x, w);
  for (double& v : x) v = 0.5 * (v + 1.0);
  for (double& v : w) v *= 0.5;
  const std::size_t n = x.size();
  if (dim == 2) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        const double a = x[i], b = x[j];
        q.push_back({{a * (1.0 - b), b, 0.0}, w[i] * w[j] * (1.0 - b)});
      }
  } else {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        for (std::size_t k = 0; k < n; ++k) {
          const double a = x[i], b = x[j], c = x[k];
          q.push_back({{a * (1.0 - b) * (1.0 - c), b * (1.0 - c), c},
                       w[i] * w[j] * w[k] * (1.0 - b) * (1.0 - c) * (1.0 - c)});
        }
  }
  return q;
}

template <class F>
const auto& perType(ElementType t, F make) {
  using R = decltype(make(t));
  static const std::array<R, 8> table = [&] {
    std::array<R, 8> a;
    for (int k = 0; k < 8; ++k) a[static_cast<std::size_t>(k)] = make(static_cast<ElementType>(k));
    return a;
  }();
  return table[static_cast<std::size_t>(t)];
}

}  // namespace

const std::vector<Vec3>& referenceNodes(ElementType t) { return perType(t, makeReferenceNodes); }

const std::vector<QuadraturePoint>& quadrature(ElementType t) { return perType(t, makeQuadrature); }

void shape(ElementType t, const Vec3& xi, ShapeValues& out) {
  const int dim = elementDim(t);
  const int n = elementNodes(t);
  const int order = elementOrder(t);
  out.n = n;
  out.dim = dim;
  if (!isSimplex(t)) {
    const auto& ref = referenceNodes(t);
    for (int a = 0; a < n; ++a) {
      std::array<double, 3> v{1, 1, 1}, d{0, 0, 0};
      for (int j = 0; j < dim; ++j) {
        const double c = ref[static_cast<std::size_t>(a)][static_cast<std::size_t>(j)];
        const int i = order == 1 ? (c < 0 ? 0 : 1) : static_cast<int>(std::lround(c + 1.0));
        lagrange1d(order, xi[static_cast<std::size_t>(j)], i, v[static_cast<std::size_t>(j)],
                   d[static_cast<std::size_t>(j)]);
      }
      out.N[static_cast<std::size_t>(a)] = v[0] * v[1] * v[2];
      auto& g = out.dN[static_cast<std::size_t>(a)];
      g = {d[0] * v[1] * v[2], v[0] * d[1] * v[2], dim == 3 ? v[0] * v[1] * d[2] : 0.0};
    }
    return;
  }
  // Barycentric coordinates L_0 = 1 - sum xi, L_j = xi_{j-1}.
  std::array<double, 4> L{};
  std::array<std::array<double, 3>, 4> dL{};
  L[0] = 1.0;
  for (int j = 0; j < dim; ++j) {
    L[0] -= xi[static_cast<std::size_t>(j)];
    L[static_cast<std::size_t>(j + 1)] = xi[static_cast<std::size_t>(j)];
    dL[0][static_cast<std::size_t>(j)] = -1.0;
    dL[static_cast<std::size_t>(j + 1)][static_cast<std::size_t>(j)] = 1.0;
  }
  const int corners = dim + 1;
  if (order == 1) {
    for (int a = 0; a < corners; ++a) {
      out.N[static_cast<std::size_t>(a)] = L[static_cast<std::size_t>(a)];
      out.dN[static_cast<std::size_t>(a)] = dL[static_cast<std::size_t>(a)];
    }
    return;
  }
  for (int a = 0; a < corners; ++a) {
    const double l = L[static_cast<std::size_t>(a)];
    out.N[static_cast<std::size_t>(a)] = l * (2.0 * l - 1.0);
    for (int j = 0; j < 3; ++j)
      out.dN[static_cast<std::size_t>(a)][static_cast<std::size_t>(j)] =
          (4.0 * l - 1.0) * dL[static_cast<std::size_t>(a)][static_cast<std::size_t>(j)];
  }
  static constexpr int tri[3][2] = {{0, 1}, {1, 2}, {2, 0}};
  static constexpr int tet[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  const int edges = dim == 2 ? 3 : 6;
  for (int e = 0; e < edges; ++e) {
    const int i = dim == 2 ? tri[e][0] : tet[e][0];
    const int k = dim == 2 ? tri[e][1] : tet[e][1];
    const auto si = static_cast<std::size_t>(i), sk = static_cast<std::size_t>(k);
    const auto a = static_cast<std::size_t>(corners + e);
    out.N[a] = 4.0 * L[si] * L[sk];
    for (std::size_t j = 0; j < 3; ++j)
      out.dN[a][j] = 4.0 * (dL[si][j] * L[sk] + L[si] * dL[sk][j]);
  }
}

bool insideReference(ElementType t, const Vec3& xi, double tol) {
  const int dim = elementDim(t);
  if (!isSimplex(t)) {
    for (int j = 0; j < dim; ++j)
      if (std::abs(xi[static_cast<std::size_t>(j)]) > 1.0 + tol) return false;
    return true;
  }
  double s = 0.0;
  for (int j = 0; j < dim; ++j) {
    if (xi[static_cast<std::size_t>(j)] < -tol) return false;
    s += xi[static_cast<std::size_t>(j)];
  }
  return s <= 1.0 + tol;
}

Vec3 mapPoint(ElementType t, const std::vector<Vec3>& nodes, const Vec3& xi) {
  ShapeValues s;
  shape(t, xi, s);
  Vec3 x{};
  for (int a = 0; a < s.n; ++a)
    for (std::size_t j = 0; j < 3; ++j)
      x[j] += s.N[static_cast<std::size_t>(a)] * nodes[static_cast<std::size_t>(a)][j];
  return x;
}

bool inverseMap(ElementType t, const std::vector<Vec3>& nodes, const Vec3& x, Vec3& xi) {
  const int dim = elementDim(t);
  // Start at the cell's centroid.
  xi = isSimplex(t) ? Vec3{1.0 / (dim + 1), 1.0 / (dim + 1), dim == 3 ? 0.25 : 0.0}
                    : Vec3{0.0, 0.0, 0.0};
  double scale = 0.0;
  for (const Vec3& p : nodes)
    for (int j = 0; j < dim; ++j)
      scale = std::max(
          scale, std::abs(p[static_cast<std::size_t>(j)] - nodes[0][static_cast<std::size_t>(j)]));
  ShapeValues s;
  for (int it = 0; it < 50; ++it) {
    shape(t, xi, s);
    Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    for (int j = 0; j < dim; ++j) r[j] = -x[static_cast<std::size_t>(j)];
    J.topLeftCorner(dim, dim).setZero();
    for (int a = 0; a < s.n; ++a) {
      const auto& X = nodes[static_cast<std::size_t>(a)];
      for (int i = 0; i < dim; ++i) {
        r[i] += s.N[static_cast<std::size_t>(a)] * X[static_cast<std::size_t>(i)];
        for (int j = 0; j < dim; ++j)
          J(i, j) += X[static_cast<std::size_t>(i)] *
                     s.dN[static_cast<std::size_t>(a)][static_cast<std::size_t>(j)];
      }
    }
    const Eigen::Vector3d d = J.partialPivLu().solve(r);
    for (int j = 0; j < dim; ++j) xi[static_cast<std::size_t>(j)] -= d[j];
    if (r.norm() <= 1e-14 * scale) return true;
    if (!std::isfinite(xi[0])) return false;
  }
  return false;
}

std::vector<FacetPoint> facetQuadrature(const SolidMesh& m, const Facet& f, int degree) {
  std::vector<double> x, w;
  gauss(degree / 2 + 2, x, w);
  for (double& v : x) v = 0.5 * (v + 1.0);
  for (double& v : w) v *= 0.5;
  std::vector<FacetPoint> out;
  auto lerp = [](const Vec3& a, const Vec3& b, double s) {
    return Vec3{a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2])};
  };
  if (m.dim == 2) {
    const Vec3& a = m.nodes[f.corners[0]];
    const Vec3& b = m.nodes[f.corners[1]];
    const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
    for (std::size_t i = 0; i < x.size(); ++i) out.push_back({lerp(a, b, x[i]), w[i] * len});
    return out;
  }
  auto triangle = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const Vec3 n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double area2 = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (std::size_t i = 0; i < x.size(); ++i)
      for (std::size_t j = 0; j < x.size(); ++j) {
        const double s = x[i] * (1.0 - x[j]), t = x[j];
        const Vec3 p{a[0] + s * u[0] + t * v[0], a[1] + s * u[1] + t * v[1],
                     a[2] + s * u[2] + t * v[2]};
        out.push_back({p, w[i] * w[j] * (1.0 - x[j]) * area2});
      }
  };
  const auto& c = f.corners;
  triangle(m.nodes[c[0]], m.nodes[c[1]], m.nodes[c[2]]);
  if (c.size() == 4) triangle(m.nodes[c[0]], m.nodes[c[2]], m.nodes[c[3]]);
  return out;
}

}  // namespace fsi::fe

namespace fsi {

bool fe::locate(const SolidMesh& m, const Vec3& x, std::size_t& e, Vec3& xi) {
  const int n = elementNodes(m.type);
  std::vector<Vec3> xs(static_cast<std::size_t>(n));
  for (std::size_t k = 0; k < m.elementCount(); ++k) {
    const std::size_t* c = m.element(k);
    for (int a = 0; a < n; ++a) xs[static_cast<std::size_t>(a)] = m.nodes[c[a]];
    // Bounding box first.
    bool out = false;
    for (int j = 0; j < m.dim && !out; ++j) {
      double lo = 1e300, hi = -1e300;
      for (const Vec3& p : xs) {
        lo = std::min(lo, p[static_cast<std::size_t>(j)]);
        hi = std::max(hi, p[static_cast<std::size_t>(j)]);
      }
      const double pad = 1e-9 * (hi - lo);
      out = x[static_cast<std::size_t>(j)] < lo - pad || x[static_cast<std::size_t>(j)] > hi + pad;
    }
    if (out) continue;
    Vec3 r{};
    if (inverseMap(m.type, xs, x, r) && insideReference(m.type, r, 1e-9)) {
      e = k;
      xi = r;
      return true;
    }
  }
  return false;
}

bool pointInMesh(const SolidMesh& m, const Vec3& x) {
  std::size_t e = 0;
  Vec3 xi{};
  return fe::locate(m, x, e, xi);
}

}  // namespace fsi
