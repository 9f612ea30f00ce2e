#pragma once
/// \file ElasticSolid.hpp
/// A geometrically nonlinear elastic solid by finite elements, total
/// Lagrangian, integrated in time on PETSc.
///
/// Equation of motion, per node and direction (reference configuration):
///   M a + C v + f_int(u) = f_ext + f_gravity
/// with the consistent mass matrix M, Rayleigh damping C = alpha M + beta K0
/// (K0 the tangent at u = 0), f_int the internal force of the second
/// Piola-Kirchhoff stress S(E) of the material, and f_ext the nodal loads
/// (setNodalForces). 2D is plane strain, per metre of depth.
///
/// Time integration is PETSc TS in its second-order form
/// (TSSetI2Function/TSSetI2Jacobian), TSALPHA2 (generalized-alpha, Chung and
/// Hulbert 1993) by default with spectral radius `spectral_radius`; each
/// step's nonlinear equations are solved by SNES (Newton, consistent
/// tangent), the linear ones by KSP/PC (direct LU by default). Every solver
/// object carries the options prefix `<name>_`, so `-gate_ts_alpha_radius
/// 0.5` or `-gate_ksp_type gmres -gate_pc_type ilu` retune one solid
/// without touching another; `<name>_static_` prefixes the static solver.
///
/// Constrained degrees of freedom (clamped, prescribed) stay in the system
/// with the equation u_i = g_i(t), scaled to the stiffness.
#include <array>
#include <cstddef>
#include <fsi/SolidMesh.hpp>
#include <fsi/Structure.hpp>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace fsi {

struct MaterialParams {
  enum class Model {
    Linear,  ///< small-strain linear elasticity (Hooke), the small-strain limit of both others
    StVenantKirchhoff,  ///< S = lambda tr(E) I + 2 mu E, E Green-Lagrange
    NeoHookean          ///< compressible: W = mu/2 (I1 - 3) - mu ln J + lambda/2 (ln J)^2
  };
  Model model = Model::NeoHookean;
  double youngs_modulus = 0.0;  ///< E [Pa]
  double poisson_ratio = 0.3;   ///< nu, in [0, 0.5)
  double density = 0.0;         ///< rho_s [kg/m^3]
};

/// A displacement imposed on a group's nodes: u(t) = value * s(t), with
/// s rising smoothly from 0 to 1 over ramp_time (1 - cos), or 1 throughout
/// when ramp_time = 0. value = 0 clamps.
struct PrescribedDisplacement {
  std::string group;
  Vec3 value{};
  double ramp_time = 0.0;  ///< [s]
  /// The directions imposed (a roller imposes one); the others stay free.
  std::array<bool, 3> directions{true, true, true};
};

/// Consistent nodal forces of a uniform traction t [Pa; N/m^2] on a
/// boundary group: f_a = integral over the group's facets of N_a t dA
/// (2D: per metre of depth). dim values per node.
std::vector<double> tractionLoads(const SolidMesh& mesh, const std::string& group, const Vec3& t);

struct SolidParams {
  std::string name = "solid";
  SolidMesh mesh;
  MaterialParams material;
  Vec3 gravity{};                                   ///< [m/s^2]
  double rayleigh_mass = 0.0;                       ///< alpha [1/s]
  double rayleigh_stiffness = 0.0;                  ///< beta [s]
  std::vector<PrescribedDisplacement> constraints;  ///< clamped and prescribed groups
  /// Generalized-alpha's spectral radius at infinite frequency: 1 keeps
  /// every mode's energy, 0 damps the unresolved ones fastest.
  double spectral_radius = 0.8;
  /// PETSc options prefix; empty: "<name>_".
  std::string options_prefix;
};

/// Checks the parameters (ranges with their reason, groups present in the
/// mesh); throws fsi::Error naming the solid and the entry.
void validate(const SolidParams& p);

/// Strain and stress at a point, Voigt order xx, yy, zz, xy, yz, xz.
using Sym6 = std::array<double, 6>;

class ElasticSolid {
 public:
  explicit ElasticSolid(SolidParams p);
  ~ElasticSolid();
  ElasticSolid(const ElasticSolid&) = delete;
  ElasticSolid& operator=(const ElasticSolid&) = delete;

  const SolidParams& params() const;
  const SolidMesh& mesh() const;
  int dim() const;
  /// Degrees of freedom: dim per node, interleaved (x0, y0[, z0], x1, ...).
  std::size_t dofs() const;

  /// Sets displacement and velocity at time() (dofs() values each) and
  /// restarts the integrator there: initial conditions.
  void setState(std::span<const double> u, std::span<const double> v);
  /// Nodal loads [N; N/m in 2D], dofs() values, held until set again.
  void setNodalForces(std::span<const double> f);
  /// One generalized-alpha step from time() to time() + dt.
  void advance(double dt);
  /// Static equilibrium under the nodal forces and gravity at time(),
  /// reached in `loadSteps` equal load increments (Newton in each).
  void solveStatic(int loadSteps);

  double time() const;
  const std::vector<double>& displacement() const;  ///< [m], dofs() values
  const std::vector<double>& velocity() const;      ///< [m/s]
  /// Newton iterations of the last advance() or solveStatic() (summed over its solves).
  int newtonIterations() const;

  /// The element holding reference point X and its reference coordinates
  /// there; false when X lies outside the mesh.
  bool locate(const Vec3& X, std::size_t& e, Vec3& xi) const;
  /// Shape functions of element e at xi, elementNodes() values.
  void shapeFunctions(std::size_t e, const Vec3& xi, std::vector<double>& N) const;

  /// Nodal Green-Lagrange strain and Cauchy stress, each the mean of its
  /// elements' values at the node.
  void nodalStrainStress(std::vector<Sym6>& strain, std::vector<Sym6>& cauchy) const;
  /// Kinetic and strain energy [J; J/m in 2D].
  double kineticEnergy() const;
  double strainEnergy() const;

  /// Time, displacement, velocity and generalized-alpha's acceleration
  /// (with whether the next step restarts the integrator) as numbers.
  /// restoreState() of the state saved just before the last advance()
  /// repeats that step exactly (PETSc's TSRollBack); any other state (a
  /// checkpoint's, in another process) is put back with its acceleration,
  /// so that the next steps are the ones the saved run took, bit for bit.
  /// (Under a -<prefix>ts_type other than alpha2 the integrator restarts
  /// there instead.)
  Structure::State saveState() const;
  void restoreState(const Structure::State& s);

  /// Bytes held per element (mesh, matrices, vectors), for the cost report.
  double bytesPerElement() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fsi
