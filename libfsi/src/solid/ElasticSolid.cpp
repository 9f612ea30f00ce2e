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

/// Newton's stopping test: PETSc's default (relative residual rtol, update
/// stol, ...), and converged too once the residual has fallen below 1e-6
/// of its first value and then stops falling (halving at least per
/// iteration): the floor the tangent's conditioning sets (a stiff plate's
/// LU solves leave ~1e-9 of the load), which rtol alone would chase to the
/// iteration cap.
PetscErrorCode newtonConverged(SNES snes, PetscInt it, PetscReal xnorm, PetscReal gnorm,
                               PetscReal f, SNESConvergedReason* reason, void* ctx) {
  PetscReal* hist = static_cast<PetscReal*>(ctx);  // {first, previous}
  PetscErrorCode ierr = SNESConvergedDefault(snes, it, xnorm, gnorm, f, reason, nullptr);
  if (ierr != 0) return ierr;
  if (it == 0) hist[0] = f;
  if (*reason == SNES_CONVERGED_ITERATING && it > 0 && f <= 1e-6 * hist[0] && f > 0.5 * hist[1])
    *reason = SNES_CONVERGED_FNORM_ABS;
  hist[1] = f;
  return 0;
}

/// Newton with full steps (no line search), the structural codes' default:
/// the consistent tangent converges quadratically near the solution, and a
/// backtracking search stalls once the residual reaches round-off.
void fullNewton(SNES snes, PetscReal* hist) {
  SNESLineSearch ls = nullptr;
  petsc::check(SNESGetLineSearch(snes, &ls), "SNESGetLineSearch");
  petsc::check(SNESLineSearchSetType(ls, SNESLINESEARCHBASIC), "SNESLineSearchSetType");
  petsc::check(SNESSetConvergenceTest(snes, newtonConverged, hist, nullptr),
               "SNESSetConvergenceTest");
}

double ramp(double t, double T) {
  if (T <= 0.0 || t >= T) return 1.0;
  return 0.5 * (1.0 - std::cos(M_PI * t / T));
}

Sym6 voigt(const Mat3& A) { return {A(0, 0), A(1, 1), A(2, 2), A(0, 1), A(1, 2), A(0, 2)}; }

}  // namespace

std::vector<double> tractionLoads(const SolidMesh& m, const std::string& group, const Vec3& tr) {
  const auto it = m.groups.find(group);
  if (it == m.groups.end())
    throw Error("boundary group '" + group + "' is not in the mesh (groups: " + m.groupList() +
                ")");
  const std::size_t dim = static_cast<std::size_t>(m.dim);
  std::vector<double> f(m.nodes.size() * dim, 0.0);
  const int nen = fsi::elementNodes(m.type);
  std::vector<Vec3> xs(static_cast<std::size_t>(nen));
  fe::ShapeValues s;
  for (const Facet& facet : it->second) {
    const std::size_t* c = m.element(facet.element);
    for (int a = 0; a < nen; ++a) xs[static_cast<std::size_t>(a)] = m.nodes[c[a]];
    for (const fe::FacetPoint& q : fe::facetQuadrature(m, facet, 2 * elementOrder(m.type))) {
      Vec3 xi{};
      if (!fe::inverseMap(m.type, xs, q.x, xi))
        throw Error("traction: facet point outside its element");
      fe::shape(m.type, xi, s);
      for (int a = 0; a < nen; ++a)
        for (std::size_t d = 0; d < dim; ++d)
          f[c[a] * dim + d] += q.weight * s.N[static_cast<std::size_t>(a)] * tr[d];
    }
  }
  return f;
}

void validate(const SolidParams& p) {
  const std::string who = "solid '" + p.name + "': ";
  const MaterialParams& m = p.material;
  if (!(m.youngs_modulus > 0.0)) throw Error(who + "youngs_modulus must be > 0 (a stiffness)");
  if (!(m.poisson_ratio >= 0.0 && m.poisson_ratio < 0.5))
    throw Error(who + "poisson_ratio must be in [0, 0.5) (0.5 is incompressible: lambda infinite)");
  if (!(m.density > 0.0))
    throw Error(who + "density must be > 0 (the mass matrix must be invertible)");
  if (!(p.rayleigh_mass >= 0.0) || !(p.rayleigh_stiffness >= 0.0))
    throw Error(who + "Rayleigh damping coefficients must be >= 0 (damping takes energy out)");
  if (!(p.spectral_radius >= 0.0 && p.spectral_radius <= 1.0))
    throw Error(who + "spectral_radius must be in [0, 1] (generalized-alpha is unstable outside)");
  if (p.mesh.elementCount() == 0) throw Error(who + "the mesh has no elements");
  if (elementDim(p.mesh.type) != p.mesh.dim)
    throw Error(who + "mesh dimension and element type disagree");
  for (const PrescribedDisplacement& c : p.constraints) {
    if (!p.mesh.groups.count(c.group))
      throw Error(who + "boundary group '" + c.group +
                  "' is not in the mesh (groups: " + p.mesh.groupList() + ")");
    if (!(c.ramp_time >= 0.0)) throw Error(who + "ramp_time must be >= 0");
  }
}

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

void ElasticSolid::Impl::setup() {
  using petsc::check;
  petsc::ensureInitialized();
  validate(p);
  if (p.options_prefix.empty()) p.options_prefix = p.name + "_";
  dim = p.mesh.dim;
  nen = fsi::elementNodes(p.mesh.type);
  const std::size_t nn = p.mesh.nodes.size();
  ndof = nn * static_cast<std::size_t>(dim);
  u.assign(ndof, 0.0);
  v.assign(ndof, 0.0);
  fext.assign(ndof, 0.0);
  fgrav.assign(ndof, 0.0);
  constrained.assign(ndof, -1);
  for (std::size_t k = 0; k < p.constraints.size(); ++k)
    for (std::size_t node : p.mesh.groupNodes(p.constraints[k].group))
      for (int d = 0; d < dim; ++d)
        if (p.constraints[k].directions[static_cast<std::size_t>(d)])
          constrained[dofOf(node, d)] = static_cast<int>(k);
  for (std::size_t i = 0; i < ndof; ++i)
    if (constrained[i] >= 0) constrainedRows.push_back(static_cast<PetscInt>(i));

  // Sparsity: a node couples to the nodes of its elements, all directions.
  std::vector<std::set<std::size_t>> adj(nn);
  for (std::size_t e = 0; e < p.mesh.elementCount(); ++e) {
    const std::size_t* c = p.mesh.element(e);
    for (int a = 0; a < nen; ++a)
      for (int b = 0; b < nen; ++b) adj[c[a]].insert(c[b]);
  }
  std::vector<PetscInt> nnz(ndof);
  for (std::size_t node = 0; node < nn; ++node)
    for (int d = 0; d < dim; ++d)
      nnz[dofOf(node, d)] = static_cast<PetscInt>(adj[node].size()) * dim;
  *M.out() = createMatrix(nnz);
  *J.out() = createMatrix(nnz);

  {
    const auto& rule = fe::quadrature(p.mesh.type);
    const std::size_t ne = p.mesh.elementCount(), nq = rule.size();
    Gq.assign(ne * nq * static_cast<std::size_t>(nen * dim), 0.0);
    wq.assign(ne * nq, 0.0);
    fe::ShapeValues sv;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, fe::kMaxNodes, 3> Gr;
    for (std::size_t e = 0; e < ne; ++e)
      for (std::size_t iq = 0; iq < nq; ++iq) {
        double detJ = 0.0;
        gradients(e, rule[iq].xi, sv, Gr, detJ);
        wq[e * nq + iq] = rule[iq].weight * detJ;
        double* g = Gq.data() + (e * nq + iq) * static_cast<std::size_t>(nen * dim);
        for (int a = 0; a < nen; ++a)
          for (int j = 0; j < dim; ++j) g[a * dim + j] = Gr(a, j);
      }
  }
  // Consistent mass, with the full dim x dim blocks (zeros off the
  // diagonal) so that M, C and the tangent share one nonzero pattern.
  const double rho = p.material.density;
  fe::ShapeValues s;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, fe::kMaxNodes, 3> G;
  for (std::size_t e = 0; e < p.mesh.elementCount(); ++e) {
    const int n = nen * dim;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxDofs, kMaxDofs> Me(
        n, n);
    Me.setZero();
    for (const fe::QuadraturePoint& q : fe::quadrature(p.mesh.type)) {
      double detJ = 0.0;
      gradients(e, q.xi, s, G, detJ);
      const double w = q.weight * detJ * rho;
      for (int a = 0; a < nen; ++a)
        for (int b = 0; b < nen; ++b)
          for (int i = 0; i < dim; ++i)
            Me(a * dim + i, b * dim + i) +=
                w * s.N[static_cast<std::size_t>(a)] * s.N[static_cast<std::size_t>(b)];
    }
    const auto d = elementDofs(e);
    check(MatSetValues(M, n, d.data(), n, d.data(), Me.data(), ADD_VALUES), "MatSetValues");
  }
  check(MatAssemblyBegin(M, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
  check(MatAssemblyEnd(M, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");

  // Gravity: f_g = M g (the consistent load of rho g).
  check(VecCreateSeq(PETSC_COMM_SELF, static_cast<PetscInt>(ndof), X.out()), "VecCreateSeq");
  check(VecDuplicate(X, V.out()), "VecDuplicate");
  check(VecDuplicate(X, R.out()), "VecDuplicate");
  {
    std::vector<double> g(ndof);
    for (std::size_t i = 0; i < ndof; ++i) g[i] = p.gravity[i % static_cast<std::size_t>(dim)];
    fromStd(g, V);
    check(MatMult(M, V, R), "MatMult");
    toStd(R, fgrav);
    check(VecZeroEntries(V), "VecZeroEntries");
  }

  // K0, the scale of the constraint rows, and Rayleigh damping.
  std::vector<double> fint(ndof);
  assemble(u, fint, J);
  {
    check(MatGetDiagonal(J, R), "MatGetDiagonal");
    PetscReal sum = 0.0;
    check(VecNorm(R, NORM_1, &sum), "VecNorm");
    kscale = sum / static_cast<double>(ndof);
  }
  if (p.rayleigh_mass > 0.0 || p.rayleigh_stiffness > 0.0) {
    check(MatDuplicate(M, MAT_COPY_VALUES, C.out()), "MatDuplicate");
    check(MatScale(C, p.rayleigh_mass), "MatScale");
    check(MatAXPY(C, p.rayleigh_stiffness, J, SAME_NONZERO_PATTERN), "MatAXPY");
  }
  // Initial state: the prescribed values at t = 0.
  for (std::size_t i = 0; i < ndof; ++i)
    if (constrained[i] >= 0) u[i] = prescribed(i, 0.0);
  fromStd(u, X);

  check(TSCreate(PETSC_COMM_SELF, ts.out()), "TSCreate");
  check(TSSetOptionsPrefix(ts, p.options_prefix.c_str()), "TSSetOptionsPrefix");
  check(TSSetProblemType(ts, TS_NONLINEAR), "TSSetProblemType");
  check(TSSetType(ts, TSALPHA2), "TSSetType");
  check(TSSetI2Function(ts, R, &Impl::i2Function, this), "TSSetI2Function");
  check(TSSetI2Jacobian(ts, J, J, &Impl::i2Jacobian, this), "TSSetI2Jacobian");
  check(TSAlpha2SetRadius(ts, p.spectral_radius), "TSAlpha2SetRadius");
  check(TSSetExactFinalTime(ts, TS_EXACTFINALTIME_MATCHSTEP), "TSSetExactFinalTime");
  check(TSSetMaxTime(ts, 1e30), "TSSetMaxTime");
  check(TSSetMaxSteps(ts, PETSC_MAX_INT), "TSSetMaxSteps");
  check(TSSetTimeStep(ts, 1e-3), "TSSetTimeStep");
  check(TSSetMaxSNESFailures(ts, 1), "TSSetMaxSNESFailures");
  SNES snes = nullptr;
  check(TSGetSNES(ts, &snes), "TSGetSNES");
  // Newton to a relative residual of 1e-10, an update below 1e-12 of the
  // displacement, or the round-off floor (newtonConverged); the fluid's
  // loads carry far more noise than any of these. Direct sparse LU for the
  // linear solves.
  check(SNESSetTolerances(snes, 1e-50, 1e-10, 1e-12, 25, 10000), "SNESSetTolerances");
  fullNewton(snes, newtonHistory);
  KSP ksp = nullptr;
  check(SNESGetKSP(snes, &ksp), "SNESGetKSP");
  check(KSPSetType(ksp, KSPPREONLY), "KSPSetType");
  PC pc = nullptr;
  check(KSPGetPC(ksp, &pc), "KSPGetPC");
  check(PCSetType(pc, PCLU), "PCSetType");
  check(TSSetFromOptions(ts), "TSSetFromOptions");
  check(TS2SetSolution(ts, X, V), "TS2SetSolution");
  check(TSSetUp(ts), "TSSetUp");
}

ElasticSolid::ElasticSolid(SolidParams p) : impl_(std::make_unique<Impl>()) {
  impl_->p = std::move(p);
  impl_->setup();
}

ElasticSolid::~ElasticSolid() = default;

const SolidParams& ElasticSolid::params() const { return impl_->p; }
const SolidMesh& ElasticSolid::mesh() const { return impl_->p.mesh; }
int ElasticSolid::dim() const { return impl_->dim; }
std::size_t ElasticSolid::dofs() const { return impl_->ndof; }
double ElasticSolid::time() const { return impl_->t; }
const std::vector<double>& ElasticSolid::displacement() const { return impl_->u; }
const std::vector<double>& ElasticSolid::velocity() const { return impl_->v; }
int ElasticSolid::newtonIterations() const { return impl_->newtonIts; }

void ElasticSolid::setState(std::span<const double> u0, std::span<const double> v0) {
  Impl& I = *impl_;
  if (u0.size() != I.ndof || v0.size() != I.ndof)
    throw Error("solid '" + I.p.name + "': setState needs " + std::to_string(I.ndof) +
                " displacements and velocities");
  Structure::State s;
  s.push_back(0.0);
  s.push_back(I.t);
  s.push_back(1.0);  // the integrator restarts
  s.insert(s.end(), u0.begin(), u0.end());
  s.insert(s.end(), v0.begin(), v0.end());
  s.resize(3 + 3 * I.ndof, 0.0);
  restoreState(s);
}

void ElasticSolid::setNodalForces(std::span<const double> f) {
  if (f.size() != impl_->ndof)
    throw Error("solid '" + impl_->p.name + "': setNodalForces got " + std::to_string(f.size()) +
                " values for " + std::to_string(impl_->ndof) + " degrees of freedom");
  std::copy(f.begin(), f.end(), impl_->fext.begin());
}

void ElasticSolid::advance(double dt) {
  using petsc::check;
  Impl& I = *impl_;
  if (!(dt > 0.0)) throw Error("solid '" + I.p.name + "': advance needs dt > 0");
  check(TSSetTimeStep(I.ts, dt), "TSSetTimeStep");
  const PetscErrorCode ierr = TSStep(I.ts);
  if (ierr != 0 && I.callbackError.empty()) {
    const char* text = nullptr;
    PetscErrorMessage(ierr, &text, nullptr);
    throw Error("solid '" + I.p.name + "': the step at t = " + std::to_string(I.t) +
                    " s did not converge (" + (text ? text : "PETSc error") +
                    "): Newton diverged (load too large for the step, or the mesh tangled); try a "
                    "smaller step, or -" +
                    I.p.options_prefix + "snes_monitor to see it" +
                    newtonFailureNote(I.ts, I.p.mesh, I.ndof),
                Error::Kind::Diverged);
  }
  if (ierr != 0) {
    // A callback's failure (an element turned inside out): the solver
    // failed at this step, named with its time, element and likely cause.
    const std::string m = std::move(I.callbackError);
    I.callbackError.clear();
    throw Error(fmt::format("solid '{}': the step from t = {:.6g} s failed: {}. The solid may be "
                            "too soft for its loads (youngs_modulus = {:g} Pa: is it in Pa?), or "
                            "the step too long for it (a smaller numerics.cfl)",
                            I.p.name, I.t, m, I.p.material.youngs_modulus),
                Error::Kind::Diverged);
  }
  TSConvergedReason reason;
  check(TSGetConvergedReason(I.ts, &reason), "TSGetConvergedReason");
  if (reason < 0)
    throw Error("solid '" + I.p.name + "': the step at t = " + std::to_string(I.t) +
                    " s did not converge (Newton diverged: load too large for the step, or the "
                    "mesh tangled); try a smaller step or -" +
                    I.p.options_prefix + "snes_monitor" + newtonFailureNote(I.ts, I.p.mesh, I.ndof),
                Error::Kind::Diverged);
  SNES snes = nullptr;
  check(TSGetSNES(I.ts, &snes), "TSGetSNES");
  PetscInt its = 0;
  check(SNESGetIterationNumber(snes, &its), "SNESGetIterationNumber");
  I.newtonIts = static_cast<int>(its);
  PetscReal tt = 0.0;
  check(TSGetTime(I.ts, &tt), "TSGetTime");
  I.t = tt;
  Vec Xs = nullptr, Vs = nullptr;
  check(TS2GetSolution(I.ts, &Xs, &Vs), "TS2GetSolution");
  Impl::toStd(Xs, I.u);
  Impl::toStd(Vs, I.v);
}

void ElasticSolid::solveStatic(int loadSteps) {
  using petsc::check;
  Impl& I = *impl_;
  if (loadSteps < 1)
    throw Error("solid '" + I.p.name + "': solveStatic needs at least one load step");
  if (!I.staticSnes.get()) {
    check(SNESCreate(PETSC_COMM_SELF, I.staticSnes.out()), "SNESCreate");
    const std::string prefix = I.p.options_prefix + "static_";
    check(SNESSetOptionsPrefix(I.staticSnes, prefix.c_str()), "SNESSetOptionsPrefix");
    check(SNESSetFunction(I.staticSnes, nullptr, &Impl::staticFunction, &I), "SNESSetFunction");
    check(SNESSetJacobian(I.staticSnes, I.J, I.J, &Impl::staticJacobian, &I), "SNESSetJacobian");
    check(SNESSetTolerances(I.staticSnes, 1e-50, 1e-10, 1e-12, 50, 10000), "SNESSetTolerances");
    fullNewton(I.staticSnes, I.staticHistory);
    KSP ksp = nullptr;
    check(SNESGetKSP(I.staticSnes, &ksp), "SNESGetKSP");
    check(KSPSetType(ksp, KSPPREONLY), "KSPSetType");
    PC pc = nullptr;
    check(KSPGetPC(ksp, &pc), "KSPGetPC");
    check(PCSetType(pc, PCLU), "PCSetType");
    check(SNESSetFromOptions(I.staticSnes), "SNESSetFromOptions");
  }
  Impl::fromStd(I.u, I.X);
  I.newtonIts = 0;
  for (int k = 1; k <= loadSteps; ++k) {
    I.staticLambda = static_cast<double>(k) / loadSteps;
    I.checkCall(SNESSolve(I.staticSnes, nullptr, I.X), "SNESSolve");
    SNESConvergedReason reason;
    check(SNESGetConvergedReason(I.staticSnes, &reason), "SNESGetConvergedReason");
    if (reason < 0)
      throw Error("solid '" + I.p.name + "': static equilibrium not reached at load step " +
                  std::to_string(k) + " of " + std::to_string(loadSteps) + " (SNES reason " +
                  std::to_string(static_cast<int>(reason)) + "); use more load steps");
    PetscInt its = 0;
    check(SNESGetIterationNumber(I.staticSnes, &its), "SNESGetIterationNumber");
    I.newtonIts += static_cast<int>(its);
  }
  I.staticLambda = 1.0;
  Impl::toStd(I.X, I.u);
  std::fill(I.v.begin(), I.v.end(), 0.0);
  setState(I.u, I.v);  // the integrator restarts from the equilibrium, at rest
}

bool ElasticSolid::locate(const Vec3& X, std::size_t& e, Vec3& xi) const {
  return fe::locate(impl_->p.mesh, X, e, xi);
}

void ElasticSolid::shapeFunctions(std::size_t e, const Vec3& xi, std::vector<double>& N) const {
  (void)e;
  fe::ShapeValues s;
  fe::shape(impl_->p.mesh.type, xi, s);
  N.assign(s.N.begin(), s.N.begin() + s.n);
}

void ElasticSolid::nodalStrainStress(std::vector<Sym6>& strain, std::vector<Sym6>& cauchy) const {
  const Impl& I = *impl_;
  const std::size_t nn = I.p.mesh.nodes.size();
  strain.assign(nn, Sym6{});
  cauchy.assign(nn, Sym6{});
  std::vector<int> count(nn, 0);
  fe::ShapeValues s;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, fe::kMaxNodes, 3> G;
  MaterialPoint mp;
  const auto& ref = fe::referenceNodes(I.p.mesh.type);
  for (std::size_t e = 0; e < I.p.mesh.elementCount(); ++e) {
    const std::size_t* c = I.p.mesh.element(e);
    for (int a = 0; a < I.nen; ++a) {
      double detJ = 0.0;
      I.gradients(e, ref[static_cast<std::size_t>(a)], s, G, detJ);
      const Mat3 F = I.deformationGradient(e, G, I.u);
      if (!(F.determinant() > 0.0)) {
        // Inverted at this node (the quadrature points, where the solve
        // holds the material, may not be): the output shows it as NaN.
        for (int k = 0; k < 6; ++k) {
          strain[c[a]][static_cast<std::size_t>(k)] = std::numeric_limits<double>::quiet_NaN();
          cauchy[c[a]][static_cast<std::size_t>(k)] = std::numeric_limits<double>::quiet_NaN();
        }
        ++count[c[a]];
        continue;
      }
      evaluateMaterial(I.p.material, F, mp, nullptr);
      const bool linear = I.p.material.model == MaterialParams::Model::Linear;
      const Mat3 E = linear ? Mat3(0.5 * (F + F.transpose()) - Mat3::Identity())
                            : Mat3(0.5 * (F.transpose() * F - Mat3::Identity()));
      const Mat3 sigma = linear ? mp.S : Mat3(F * mp.S * F.transpose() / F.determinant());
      const Sym6 ev = voigt(E), sv = voigt(sigma);
      for (int k = 0; k < 6; ++k) {
        strain[c[a]][static_cast<std::size_t>(k)] += ev[static_cast<std::size_t>(k)];
        cauchy[c[a]][static_cast<std::size_t>(k)] += sv[static_cast<std::size_t>(k)];
      }
      ++count[c[a]];
    }
  }
  for (std::size_t n = 0; n < nn; ++n)
    if (count[n] > 0)
      for (int k = 0; k < 6; ++k) {
        strain[n][static_cast<std::size_t>(k)] /= count[n];
        cauchy[n][static_cast<std::size_t>(k)] /= count[n];
      }
}

double ElasticSolid::kineticEnergy() const {
  // In vectors of its own (the integrator's residual R is left alone).
  const Impl& I = *impl_;
  petsc::VecHandle v, Mv;
  petsc::check(VecDuplicate(I.X, v.out()), "VecDuplicate");
  petsc::check(VecDuplicate(I.X, Mv.out()), "VecDuplicate");
  Impl::fromStd(I.v, v);
  PetscScalar vMv = 0.0;
  petsc::check(MatMult(I.M, v, Mv), "MatMult");
  petsc::check(VecDot(v, Mv, &vMv), "VecDot");
  return 0.5 * vMv;
}

double ElasticSolid::strainEnergy() const {
  const Impl& I = *impl_;
  double W = 0.0;
  fe::ShapeValues s;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, fe::kMaxNodes, 3> G;
  MaterialPoint mp;
  for (std::size_t e = 0; e < I.p.mesh.elementCount(); ++e)
    for (const fe::QuadraturePoint& q : fe::quadrature(I.p.mesh.type)) {
      double detJ = 0.0, w = 0.0;
      I.gradients(e, q.xi, s, G, detJ);
      evaluateMaterial(I.p.material, I.deformationGradient(e, G, I.u), mp, &w);
      W += q.weight * detJ * w;
    }
  return W;
}

// The state: [unused (0), t, restart flag, u, v, a]; the flag is 0 when the
// state carries generalized-alpha's acceleration a (the next step starts
// from it), 1 when the integrator must restart there. Saving changes
// nothing; a restore always sets the whole state (TSRollBack of the last
// step, which an implicit step's repeat could use, gives the same bits:
// ElasticSolid.QueriesBetweenStepsChangeNothing).
Structure::State ElasticSolid::saveState() const {
  const Impl& I = *impl_;
  Structure::State s;
  s.reserve(3 + 3 * I.ndof);
  s.push_back(0.0);
  s.push_back(I.t);
  s.push_back(1.0);  // the next step restarts the integrator, unless:
  s.insert(s.end(), I.u.begin(), I.u.end());
  s.insert(s.end(), I.v.begin(), I.v.end());
  s.resize(3 + 3 * I.ndof, 0.0);
  if (saveAlpha2Acceleration(I.ts, I.ndof, s.data() + 3 + 2 * I.ndof)) s[2] = 0.0;
  return s;
}

void ElasticSolid::restoreState(const Structure::State& s) {
  using petsc::check;
  Impl& I = *impl_;
  if (s.size() != 3 + 3 * I.ndof)
    throw Error("solid '" + I.p.name + "': a saved state of " + std::to_string(s.size()) +
                " numbers does not fit this solid");
  std::copy(s.begin() + 3, s.begin() + 3 + static_cast<long>(I.ndof), I.u.begin());
  std::copy(s.begin() + 3 + static_cast<long>(I.ndof),
            s.begin() + 3 + 2 * static_cast<long>(I.ndof), I.v.begin());
  I.t = s[1];
  // The saved acceleration goes where TSALPHA2 takes the next step's
  // starting one from, so the steps go on as they would have; without
  // one, the integrator restarts there.
  Impl::fromStd(I.u, I.X);
  Impl::fromStd(I.v, I.V);
  check(TSSetTime(I.ts, I.t), "TSSetTime");
  check(TS2SetSolution(I.ts, I.X, I.V), "TS2SetSolution");
  if (!(s[2] == 0.0 && loadAlpha2Acceleration(I.ts, I.ndof, s.data() + 3 + 2 * I.ndof)))
    check(TSRestartStep(I.ts), "TSRestartStep");
}

double ElasticSolid::bytesPerElement() const {
  const Impl& I = *impl_;
  MatInfo info;
  double bytes = 0.0;
  for (Mat A : {I.M.get(), I.C.get(), I.J.get()}) {
    if (!A) continue;
    petsc::check(MatGetInfo(A, MAT_LOCAL, &info), "MatGetInfo");
    bytes += info.memory;
  }
  bytes += static_cast<double>(I.p.mesh.nodes.size() * sizeof(Vec3) +
                               I.p.mesh.connectivity.size() * sizeof(std::size_t));
  bytes += static_cast<double>(I.ndof) * sizeof(double) * 4.0;  // u, v, fext, fgrav
  bytes += static_cast<double>(I.ndof) * sizeof(PetscScalar) *
           12.0;  // X, V, R and TSALPHA2's 9 work vectors
  return bytes / static_cast<double>(I.p.mesh.elementCount());
}

}  // namespace fsi
