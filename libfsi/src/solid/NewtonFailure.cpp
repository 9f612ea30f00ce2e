#include "NewtonFailure.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "Element.hpp"

namespace fsi {

std::string newtonFailureNote(TS ts, const SolidMesh& mesh, std::size_t ndof) {
  SNES snes = nullptr;
  Vec x = nullptr;
  if (TSGetSNES(ts, &snes) != 0 || SNESGetSolution(snes, &x) != 0 || !x) return "";
  PetscInt n = 0;
  if (VecGetSize(x, &n) != 0 || static_cast<std::size_t>(n) != ndof) return "";
  std::vector<double> u(ndof);
  const PetscScalar* a = nullptr;
  if (VecGetArrayRead(x, &a) != 0) return "";
  std::copy(a, a + ndof, u.begin());
  VecRestoreArrayRead(x, &a);
  const int dim = mesh.dim;
  const int nen = elementNodes(mesh.type);
  fe::ShapeValues s;
  double worst = std::numeric_limits<double>::infinity();
  std::size_t we = 0;
  for (std::size_t e = 0; e < mesh.elementCount(); ++e) {
    const std::size_t* c = mesh.element(e);
    for (const fe::QuadraturePoint& q : fe::quadrature(mesh.type)) {
      fe::shape(mesh.type, q.xi, s);
      // dX/dxi and du/dxi (padded with the identity and zero in 2D), F =
      // I + du/dxi (dX/dxi)^-1.
      Eigen::Matrix3d J = Eigen::Matrix3d::Identity(), H = Eigen::Matrix3d::Zero();
      for (int i = 0; i < dim; ++i)
        for (int j = 0; j < dim; ++j) J(i, j) = 0.0;
      for (int k = 0; k < nen; ++k)
        for (int i = 0; i < dim; ++i)
          for (int j = 0; j < dim; ++j) {
            const double dN = s.dN[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)];
            J(i, j) += mesh.nodes[c[k]][static_cast<std::size_t>(i)] * dN;
            H(i, j) += u[c[k] * static_cast<std::size_t>(dim) + static_cast<std::size_t>(i)] * dN;
          }
      const double det = (Eigen::Matrix3d::Identity() + H * J.inverse()).determinant();
      if (!(det >= worst)) {
        worst = det;
        we = e;
      }
    }
  }
  std::ostringstream o;
  o << "; at the last Newton iterate element " << we << " (0-based, nodes";
  const std::size_t* c = mesh.element(we);
  for (int k = 0; k < nen; ++k) o << (k ? ", " : " ") << c[k];
  o << ") has det F = " << worst
    << (std::isnan(worst) ? " (not a number)"
        : worst <= 0.0    ? " (inverted)"
                          : "");
  return o.str();
}

}  // namespace fsi
