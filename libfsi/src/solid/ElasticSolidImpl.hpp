#pragma once
/// \file ElasticSolidImpl.hpp
/// The inside of fsi::ElasticSolid (internal to libfsi): the materials,
/// the element forces and their assembly, the PETSc callbacks. Its set-up
/// and time step are ElasticSolid.cpp's; the post-processing and the
/// state's save and restore SolidResults.cpp's. Header-only where the
/// assembly inlines it (the materials), so that splitting the file moved
/// no bit of a result.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fsi/ElasticSolid.hpp>
#include <fsi/Error.hpp>
#include <limits>
#include <set>

#include "../petsc/Petsc.hpp"
#include "Alpha2State.hpp"
#include "Element.hpp"
#include "NewtonFailure.hpp"

namespace fsi {

// Internal to each file that includes this (as they were to ElasticSolid.cpp
// before it was split): the same inlining, the same bits.
namespace {

using Mat3 = Eigen::Matrix3d;
constexpr int kMaxDofs = fe::kMaxNodes * 3;
using ElMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDofs, kMaxDofs>;
using ElVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDofs, 1>;

/// The material at one point: second Piola-Kirchhoff stress S and the
/// material tangent dS/dE (C_ijkl, stored [i][j][k][l]) for deformation
/// gradient F (3x3; plane strain: F_33 = 1, F_i3 = F_3i = 0).
struct MaterialPoint {
  Mat3 S;
  double C[3][3][3][3];
};

void lame(const MaterialParams& m, double& lambda, double& mu) {
  const double E = m.youngs_modulus, nu = m.poisson_ratio;
  lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  mu = E / (2.0 * (1.0 + nu));
}

void evaluateMaterial(const MaterialParams& m, const Mat3& F, MaterialPoint& out, double* energy) {
  double lambda = 0.0, mu = 0.0;
  lame(m, lambda, mu);
  const Mat3 I = Mat3::Identity();
  auto kd = [](int i, int j) { return i == j ? 1.0 : 0.0; };
  if (m.model == MaterialParams::Model::NeoHookean) {
    const double J = F.determinant();
    if (!(J > 0.0)) throw Error("elastic solid: an element turned inside out (det F <= 0)");
    const Mat3 Cg = F.transpose() * F;
    const Mat3 Ci = Cg.inverse();
    const double lnJ = std::log(J);
    out.S = mu * (I - Ci) + lambda * lnJ * Ci;
    const double c = mu - lambda * lnJ;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < 3; ++l)
            out.C[i][j][k][l] =
                lambda * Ci(i, j) * Ci(k, l) + c * (Ci(i, k) * Ci(j, l) + Ci(i, l) * Ci(j, k));
    if (energy) *energy = 0.5 * mu * (Cg.trace() - 3.0) - mu * lnJ + 0.5 * lambda * lnJ * lnJ;
    return;
  }
  Mat3 E;
  if (m.model == MaterialParams::Model::Linear)
    E = 0.5 * (F + F.transpose()) - I;
  else
    E = 0.5 * (F.transpose() * F - I);
  out.S = lambda * E.trace() * I + 2.0 * mu * E;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l)
          out.C[i][j][k][l] =
              lambda * kd(i, j) * kd(k, l) + mu * (kd(i, k) * kd(j, l) + kd(i, l) * kd(j, k));
  if (energy) *energy = 0.5 * (out.S.array() * E.array()).sum();
}

[[maybe_unused]] double ramp(double t, double T) {
  if (T <= 0.0 || t >= T) return 1.0;
  return 0.5 * (1.0 - std::cos(M_PI * t / T));
}

[[maybe_unused]] Sym6 voigt(const Mat3& A) {
  return {A(0, 0), A(1, 1), A(2, 2), A(0, 1), A(1, 2), A(0, 2)};
}

}  // namespace

struct ElasticSolid::Impl {
  SolidParams p;
  int dim = 2;
  int nen = 0;  ///< nodes per element
  std::size_t ndof = 0;
  std::vector<double> u, v, fext, fgrav;
  std::vector<int> constrained;  ///< per dof: index into constraints, or -1
  std::vector<PetscInt> constrainedRows;
  double kscale = 1.0;  ///< scale of the constraint rows (a diagonal stiffness)
  petsc::Handle<Mat, MatDestroy> M, C, J;
  petsc::VecHandle X, V, R;
  petsc::TSHandle ts;
  petsc::Handle<SNES, SNESDestroy> staticSnes;
  double t = 0.0;
  double staticLambda = 1.0;  ///< load factor during solveStatic()
  int newtonIts = 0;
  PetscReal newtonHistory[2] = {0, 0}, staticHistory[2] = {0, 0};  ///< for newtonConverged
  /// What went wrong inside a PETSc callback (thrown again by the caller).
  std::string callbackError;
  Error::Kind callbackKind = Error::Kind::Run;

  /// Runs a callback's body; an fsi::Error becomes a PETSc error code
  /// whose message the caller throws again (see rethrow()).
  template <class F>
  PetscErrorCode guarded(F body) {
    try {
      body();
    } catch (const Error& e) {
      callbackError = e.what();
      callbackKind = e.kind();
      return PETSC_ERR_NOT_CONVERGED;
    } catch (const std::exception& e) {
      callbackError = e.what();
      callbackKind = Error::Kind::Run;
      return PETSC_ERR_NOT_CONVERGED;
    }
    return 0;
  }
  /// check() that prefers the callback's own message.
  void checkCall(PetscErrorCode ierr, const char* what) {
    if (ierr != 0 && !callbackError.empty()) {
      const std::string m = std::move(callbackError);
      callbackError.clear();
      throw Error(m, callbackKind);
    }
    petsc::check(ierr, what);
  }

  /// Per element and quadrature point: the reference gradients dN/dX
  /// (nen x dim, row-major) and the weight times det J0, computed once
  /// (total Lagrangian: the reference configuration never changes).
  std::vector<double> Gq, wq;

  void referenceGradients(
      std::size_t e, std::size_t iq,
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, fe::kMaxNodes, 3>& G) const {
    const std::size_t nq = fe::quadrature(p.mesh.type).size();
    const double* g = Gq.data() + (e * nq + iq) * static_cast<std::size_t>(nen * dim);
    G.resize(nen, dim);
    for (int a = 0; a < nen; ++a)
      for (int j = 0; j < dim; ++j) G(a, j) = g[a * dim + j];
  }

  std::size_t dofOf(std::size_t node, int d) const {
    return node * static_cast<std::size_t>(dim) + static_cast<std::size_t>(d);
  }

  /// Reference gradients G (nen x dim) and det J0 at quadrature point xi.
  void gradients(std::size_t e, const Vec3& xi, fe::ShapeValues& s,
                 Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, fe::kMaxNodes, 3>& G,
                 double& detJ) const {
    fe::shape(p.mesh.type, xi, s);
    const std::size_t* c = p.mesh.element(e);
    Mat3 J0 = Mat3::Identity();  // padded with the identity in 2D
    for (int i = 0; i < dim; ++i)
      for (int j = 0; j < dim; ++j) J0(i, j) = 0.0;
    for (int a = 0; a < nen; ++a)
      for (int i = 0; i < dim; ++i)
        for (int j = 0; j < dim; ++j)
          J0(i, j) += p.mesh.nodes[c[a]][static_cast<std::size_t>(i)] *
                      s.dN[static_cast<std::size_t>(a)][static_cast<std::size_t>(j)];
    detJ = J0.determinant();
    if (!(detJ > 0.0))
      throw Error("solid '" + p.name + "': element " + std::to_string(e) +
                  " has a non-positive Jacobian (tangled or wrongly ordered nodes)");
    const Mat3 Jinv = J0.inverse();
    G.resize(nen, dim);
    for (int a = 0; a < nen; ++a)
      for (int j = 0; j < dim; ++j) {
        double g = 0.0;
        for (int k = 0; k < dim; ++k)
          g += s.dN[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)] * Jinv(k, j);
        G(a, j) = g;
      }
  }

  Mat3 deformationGradient(
      std::size_t e,
      const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, fe::kMaxNodes, 3>& G,
      const std::vector<double>& disp) const {
    Mat3 F = Mat3::Identity();
    const std::size_t* c = p.mesh.element(e);
    for (int a = 0; a < nen; ++a)
      for (int i = 0; i < dim; ++i)
        for (int j = 0; j < dim; ++j) F(i, j) += disp[dofOf(c[a], i)] * G(a, j);
    return F;
  }

  /// Element internal force and (if K) tangent at displacement disp.
  void elementForce(std::size_t e, const std::vector<double>& disp, ElVec& f, ElMat* K) const {
    const int n = nen * dim;
    f.setZero(n);
    if (K) K->setZero(n, n);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, fe::kMaxNodes, 3> G;
    MaterialPoint mp;
    const bool linear = p.material.model == MaterialParams::Model::Linear;
    const std::size_t nq = fe::quadrature(p.mesh.type).size();
    for (std::size_t iq = 0; iq < nq; ++iq) {
      referenceGradients(e, iq, G);
      const double w = wq[e * nq + iq];
      const Mat3 F = deformationGradient(e, G, disp);
      evaluateMaterial(p.material, F, mp, nullptr);
      const Mat3 Fk = linear ? Mat3::Identity() : F;  // kinematics of the force
      const Mat3 P = Fk * mp.S;
      for (int a = 0; a < nen; ++a)
        for (int i = 0; i < dim; ++i) {
          double s2 = 0.0;
          for (int j = 0; j < dim; ++j) s2 += P(i, j) * G(a, j);
          f[a * dim + i] += w * s2;
        }
      if (!K) continue;
      // A_ijkl = dP_ij/dF_kl = delta_ik S_jl + F_im C_mjpl F_kp.
      double A[3][3][3][3];
      for (int i = 0; i < dim; ++i)
        for (int j = 0; j < dim; ++j)
          for (int k = 0; k < dim; ++k)
            for (int l = 0; l < dim; ++l) {
              double v2 = (!linear && i == k) ? mp.S(j, l) : 0.0;
              for (int m = 0; m < dim; ++m)
                for (int pp = 0; pp < dim; ++pp) v2 += Fk(i, m) * mp.C[m][j][pp][l] * Fk(k, pp);
              A[i][j][k][l] = v2;
            }
      // K_(ai)(bk) = G_aj A_ijkl G_bl.
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDofs, 9> T(n, dim * dim);
      for (int a = 0; a < nen; ++a)
        for (int i = 0; i < dim; ++i)
          for (int k = 0; k < dim; ++k)
            for (int l = 0; l < dim; ++l) {
              double v2 = 0.0;
              for (int j = 0; j < dim; ++j) v2 += G(a, j) * A[i][j][k][l];
              T(a * dim + i, k * dim + l) = w * v2;
            }
      for (int b = 0; b < nen; ++b)
        for (int k = 0; k < dim; ++k)
          for (int r = 0; r < n; ++r) {
            double v2 = 0.0;
            for (int l = 0; l < dim; ++l) v2 += T(r, k * dim + l) * G(b, l);
            (*K)(r, b * dim + k) += v2;
          }
    }
  }

  std::vector<PetscInt> elementDofs(std::size_t e) const {
    std::vector<PetscInt> d(static_cast<std::size_t>(nen * dim));
    const std::size_t* c = p.mesh.element(e);
    for (int a = 0; a < nen; ++a)
      for (int i = 0; i < dim; ++i)
        d[static_cast<std::size_t>(a * dim + i)] = static_cast<PetscInt>(dofOf(c[a], i));
    return d;
  }

  /// Internal force (into fint, full length) and, if K, the tangent into K.
  void assemble(const std::vector<double>& disp, std::vector<double>& fint, Mat K) const {
    std::fill(fint.begin(), fint.end(), 0.0);
    if (K) petsc::check(MatZeroEntries(K), "MatZeroEntries");
    ElVec fe;
    ElMat Ke;
    for (std::size_t e = 0; e < p.mesh.elementCount(); ++e) {
      try {
        elementForce(e, disp, fe, K ? &Ke : nullptr);
      } catch (const Error& err) {  // the element named: an inverted one, say
        std::string nodes;
        const std::size_t* c = p.mesh.element(e);
        for (int a = 0; a < nen; ++a) nodes += (a ? " " : "") + std::to_string(c[a]);
        throw Error(
            "element " + std::to_string(e) + " (0-based; nodes " + nodes + "): " + err.what(),
            Error::Kind::Diverged);
      }
      const auto d = elementDofs(e);
      for (std::size_t r = 0; r < d.size(); ++r)
        fint[static_cast<std::size_t>(d[r])] += fe[static_cast<int>(r)];
      if (K) {
        Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxDofs, kMaxDofs>
            Kr = Ke;
        petsc::check(MatSetValues(K, static_cast<PetscInt>(d.size()), d.data(),
                                  static_cast<PetscInt>(d.size()), d.data(), Kr.data(), ADD_VALUES),
                     "MatSetValues");
      }
    }
    if (K) {
      petsc::check(MatAssemblyBegin(K, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
      petsc::check(MatAssemblyEnd(K, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
    }
  }

  /// Prescribed value of constrained dof i at time tt.
  double prescribed(std::size_t i, double tt) const {
    const PrescribedDisplacement& c = p.constraints[static_cast<std::size_t>(constrained[i])];
    return c.value[i % static_cast<std::size_t>(dim)] * ramp(tt, c.ramp_time);
  }

  static void toStd(Vec x, std::vector<double>& out) {
    const PetscScalar* a = nullptr;
    petsc::check(VecGetArrayRead(x, &a), "VecGetArrayRead");
    std::copy(a, a + out.size(), out.begin());
    petsc::check(VecRestoreArrayRead(x, &a), "VecRestoreArrayRead");
  }
  static void fromStd(const std::vector<double>& in, Vec x) {
    PetscScalar* a = nullptr;
    petsc::check(VecGetArray(x, &a), "VecGetArray");
    std::copy(in.begin(), in.end(), a);
    petsc::check(VecRestoreArray(x, &a), "VecRestoreArray");
  }

  /// Scratch of the callbacks: the displacement they are called at and
  /// its internal force.
  std::vector<double> scratchU, scratchF;
  /// The internal force at displacement U into scratchF (U into
  /// scratchU) and, if K, the tangent there into K.
  void evaluateAt(Vec U, Mat K) {
    scratchU.resize(ndof);
    scratchF.resize(ndof);
    toStd(U, scratchU);
    assemble(scratchU, scratchF, K);
  }
  /// A tangent's constraint rows: kscale on the diagonal, zero elsewhere.
  void constrainRows(Mat K) const {
    petsc::check(MatZeroRows(K, static_cast<PetscInt>(constrainedRows.size()),
                             constrainedRows.data(), kscale, nullptr, nullptr),
                 "MatZeroRows");
  }

  // F(t, U, V, A) = M A + C V + f_int(U) - f_ext - f_gravity; constrained
  // rows kscale (U_i - g_i(t)).
  static PetscErrorCode i2Function(TS, PetscReal tt, Vec U, Vec Vv, Vec A, Vec F, void* ctx) {
    auto& I = *static_cast<Impl*>(ctx);
    return I.guarded([&] {
      I.evaluateAt(U, nullptr);
      const std::vector<double>&disp = I.scratchU, &fint = I.scratchF;
      petsc::check(MatMult(I.M, A, F), "PETSc");
      if (I.C.get()) petsc::check(MatMultAdd(I.C, Vv, F, F), "PETSc");
      PetscScalar* f = nullptr;
      petsc::check(VecGetArray(F, &f), "PETSc");
      for (std::size_t i = 0; i < I.ndof; ++i) {
        if (I.constrained[i] >= 0)
          f[i] = I.kscale * (disp[i] - I.prescribed(i, tt));
        else
          f[i] += fint[i] - I.fext[i] - I.fgrav[i];
      }
      petsc::check(VecRestoreArray(F, &f), "PETSc");
    });
  }

  static PetscErrorCode i2Jacobian(TS, PetscReal, Vec U, Vec, Vec, PetscReal shiftV,
                                   PetscReal shiftA, Mat Jm, Mat, void* ctx) {
    auto& I = *static_cast<Impl*>(ctx);
    return I.guarded([&] {
      I.evaluateAt(U, Jm);
      petsc::check(MatAXPY(Jm, shiftA, I.M, SAME_NONZERO_PATTERN), "PETSc");
      if (I.C.get()) petsc::check(MatAXPY(Jm, shiftV, I.C, SAME_NONZERO_PATTERN), "PETSc");
      I.constrainRows(Jm);
    });
  }

  // Static residual: f_int(U) - lambda (f_ext + f_gravity); constrained rows as above.
  static PetscErrorCode staticFunction(SNES, Vec U, Vec F, void* ctx) {
    auto& I = *static_cast<Impl*>(ctx);
    return I.guarded([&] {
      I.evaluateAt(U, nullptr);
      const std::vector<double>& disp = I.scratchU;
      std::vector<double>& fint = I.scratchF;
      for (std::size_t i = 0; i < I.ndof; ++i)
        fint[i] = I.constrained[i] >= 0
                      ? I.kscale * (disp[i] - I.staticLambda * I.prescribed(i, I.t))
                      : fint[i] - I.staticLambda * (I.fext[i] + I.fgrav[i]);
      fromStd(fint, F);
    });
  }
  static PetscErrorCode staticJacobian(SNES, Vec U, Mat Jm, Mat, void* ctx) {
    auto& I = *static_cast<Impl*>(ctx);
    return I.guarded([&] {
      I.evaluateAt(U, Jm);
      I.constrainRows(Jm);
    });
  }

  Mat createMatrix(const std::vector<PetscInt>& nnz) const {
    Mat A = nullptr;
    petsc::check(MatCreateSeqAIJ(PETSC_COMM_SELF, static_cast<PetscInt>(ndof),
                                 static_cast<PetscInt>(ndof), 0, nnz.data(), &A),
                 "MatCreateSeqAIJ");
    petsc::check(MatSetOption(A, MAT_KEEP_NONZERO_PATTERN, PETSC_TRUE), "MatSetOption");
    return A;
  }

  void setup();
};

}  // namespace fsi
