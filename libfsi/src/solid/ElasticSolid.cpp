/// \file ElasticSolid.cpp
/// The elastic solid's set-up (mesh, matrices, PETSc TS and SNES) and its
/// time step and static solve; the inside is ElasticSolidImpl.hpp's.
#include "ElasticSolidImpl.hpp"

namespace fsi {

namespace {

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
