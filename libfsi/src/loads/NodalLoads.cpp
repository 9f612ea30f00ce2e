#include <cmath>
#include <fsi/Error.hpp>
#include <fsi/NodalLoads.hpp>
#include <iomanip>
#include <map>

#include "../mesh/SurfaceMesh.hpp"

namespace fsi {

namespace {

/// R^T v for the rotation of unit quaternion q (w, x, y, z): world to body.
Vec3 toBody(const std::array<double, 4>& q, const Vec3& v) {
  const double w = q[0], x = -q[1], y = -q[2], z = -q[3];  // the conjugate
  const Vec3 t{2.0 * (y * v[2] - z * v[1]), 2.0 * (z * v[0] - x * v[2]),
               2.0 * (x * v[1] - y * v[0])};
  return {v[0] + w * t[0] + (y * t[2] - z * t[1]), v[1] + w * t[1] + (z * t[0] - x * t[2]),
          v[2] + w * t[2] + (x * t[1] - y * t[0])};
}

}  // namespace

NodalLoads::NodalLoads(const StructuralMesh& mesh, const std::vector<Vec3>& points, double dp,
                       int layers, const std::string& who)
    : dim_(mesh.dim) {
  // The surface mesh of the boundary's corner nodes, renumbered.
  std::map<std::size_t, std::size_t> local;
  for (const auto& f : mesh.surface)
    for (int j = 0; j < mesh.dim; ++j) local.emplace(f[static_cast<std::size_t>(j)], 0);
  std::vector<Vec3> xs;
  for (auto& [global, l] : local) {
    l = nodes_.size();
    nodes_.push_back(global);
    xs.push_back(mesh.nodes[global]);
  }
  std::vector<std::array<std::size_t, 3>> facets;
  for (const auto& f : mesh.surface)
    facets.push_back({local[f[0]], local[f[1]], mesh.dim == 3 ? local[f[2]] : 0});
  const SurfaceMesh surface(mesh.dim, xs, facets, who + ": the boundary of " + mesh.path);
  for (const Vec3& x : points) {
    std::size_t f = 0;
    const Vec3 q = surface.nearest(x, f);
    const double d = std::hypot(q[0] - x[0], q[1] - x[1], q[2] - x[2]);
    if (d > (layers + 1) * dp)
      throw Error(who + ": the body's particle at (" + std::to_string(x[0]) + ", " +
                  std::to_string(x[1]) + ", " + std::to_string(x[2]) + ") is " +
                  std::to_string(d / dp) + " dp from the surface of " + mesh.path +
                  ": the mesh is not the body's (same place, same units?)");
    ties_.push_back(surface.facetLoadTie(f, x));
  }
  impulse_.assign(nodes_.size() * static_cast<std::size_t>(dim_), 0.0);
}

NodalLoads::~NodalLoads() = default;
NodalLoads::NodalLoads(NodalLoads&&) noexcept = default;

void NodalLoads::add(const InterfaceLoads& loads, const BodyLoads& total,
                     const std::array<double, 4>& q, double dt) {
  const std::size_t D = static_cast<std::size_t>(dim_);
  std::vector<Vec3>& nodal = scratch_;
  nodal.assign(nodes_.size(), Vec3{});
  for (std::size_t i = 0; i < loads.size(); ++i) {
    Vec3 f{};
    for (int d = 0; d < 3; ++d) f[d] = loads.pressure[i][d] + loads.viscous[i][d];
    SurfaceMesh::addLoad(ties_[loads.point[i]], toBody(q, f), nodal);
  }
  for (std::size_t a = 0; a < nodal.size(); ++a)
    for (std::size_t d = 0; d < D; ++d) impulse_[a * D + d] += dt * nodal[a][d];
  const Vec3 F = toBody(q, total.force), M = toBody(q, total.moment);
  for (int d = 0; d < 3; ++d) {
    totalImpulse_[static_cast<std::size_t>(d)] += dt * F[d];
    totalImpulse_[static_cast<std::size_t>(d) + 3] += dt * M[d];
  }
  span_ += dt;
}

void NodalLoads::mean(std::vector<double>& nodal, std::array<double, 6>& total) const {
  nodal.resize(impulse_.size());
  for (std::size_t i = 0; i < impulse_.size(); ++i) nodal[i] = impulse_[i] / span_;
  for (std::size_t i = 0; i < 6; ++i) total[i] = totalImpulse_[i] / span_;
}

void NodalLoads::reset() {
  std::fill(impulse_.begin(), impulse_.end(), 0.0);
  totalImpulse_ = {};
  span_ = 0.0;
}

void writeCalculixLoads(std::ostream& out, int dim, const std::vector<std::int64_t>& ids,
                        const std::vector<double>& times,
                        const std::vector<std::vector<double>>& rows, double at,
                        const std::string& comment) {
  if (times.empty() || rows.size() != times.size())
    throw Error("export-loads: the load history has no rows");
  const std::size_t D = static_cast<std::size_t>(dim);
  // ccx reads a number from at most 20 characters: 13 significant digits
  // ("-1.234567890123e-05" is 19).
  out << std::setprecision(13);
  out << "** " << comment << "\n";
  out << "** Nodal forces [N" << (dim == 2 ? " per metre of depth" : "")
      << "], directions 1 = x, 2 = y" << (dim == 3 ? ", 3 = z" : "") << "\n";
  if (at >= 0.0) {
    std::size_t best = 0;
    for (std::size_t r = 0; r < times.size(); ++r)
      if (std::abs(times[r] - at) < std::abs(times[best] - at)) best = r;
    out << "** The output time nearest " << at << " s: t = " << times[best] << " s\n*CLOAD\n";
    for (std::size_t a = 0; a < ids.size(); ++a)
      for (std::size_t d = 0; d < D; ++d) {
        const double v = rows[best][a * D + d];
        if (v != 0.0) out << ids[a] << ", " << d + 1 << ", " << v << "\n";
      }
    return;
  }
  out << "** " << times.size() << " output times from " << times.front() << " to " << times.back()
      << " s; one amplitude per node and direction\n";
  std::vector<std::string> names;
  for (std::size_t a = 0; a < ids.size(); ++a)
    for (std::size_t d = 0; d < D; ++d) {
      bool any = false;
      for (const auto& r : rows) any = any || r[a * D + d] != 0.0;
      if (!any) continue;
      std::string name = "F";  // (appended: GCC 12 warns falsely on the + chain)
      name += std::to_string(ids[a]);
      name += '_';
      name += static_cast<char>('1' + d);
      out << "*AMPLITUDE, NAME=" << name << ", TIME=TOTAL TIME\n";
      for (std::size_t r = 0; r < times.size(); ++r)
        out << times[r] << ", " << rows[r][a * D + d]
            << ((r % 4 == 3 || r + 1 == times.size()) ? "\n" : ", ");
      names.push_back(name);
    }
  std::size_t k = 0;
  for (std::size_t a = 0; a < ids.size(); ++a)
    for (std::size_t d = 0; d < D; ++d) {
      bool any = false;
      for (const auto& r : rows) any = any || r[a * D + d] != 0.0;
      if (!any) continue;
      out << "*CLOAD, AMPLITUDE=" << names[k++] << "\n" << ids[a] << ", " << d + 1 << ", 1.0\n";
    }
}

std::vector<double> NodalLoads::sums() const {
  std::vector<double> s(impulse_);
  s.insert(s.end(), totalImpulse_.begin(), totalImpulse_.end());
  s.push_back(span_);
  return s;
}

void NodalLoads::setSums(const std::vector<double>& s) {
  if (s.size() != impulse_.size() + 7)
    throw Error("nodal loads: " + std::to_string(s.size()) + " saved sums for " +
                    std::to_string(impulse_.size() + 7),
                Error::Kind::Input);
  std::copy(s.begin(), s.begin() + static_cast<long>(impulse_.size()), impulse_.begin());
  for (std::size_t k = 0; k < 6; ++k) totalImpulse_[k] = s[impulse_.size() + k];
  span_ = s.back();
}

}  // namespace fsi
