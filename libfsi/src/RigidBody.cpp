#include <algorithm>
#include <cmath>
#include <fsi/RigidBody.hpp>
#include <limits>
#include <numbers>

#include "petsc/Petsc.hpp"

namespace fsi {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// State vector: position (3), quaternion w, x, y, z (4), velocity (3),
// angular velocity in the world frame (3).
constexpr int kX = 0, kQ = 3, kV = 7, kW = 10, kSize = 13;

using Quat = std::array<double, 4>;

Mat3 rotation(const Quat& q) {  // body to world
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

Vec3 mul(const Mat3& A, const Vec3& v) {
  return {A[0] * v[0] + A[1] * v[1] + A[2] * v[2], A[3] * v[0] + A[4] * v[1] + A[5] * v[2],
          A[6] * v[0] + A[7] * v[1] + A[8] * v[2]};
}

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// World inertia R I_body R^T.
Mat3 worldInertia(const Mat3& R, const Mat3& Ib) {
  Mat3 RI{}, out{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) RI[3 * i + j] += R[3 * i + k] * Ib[3 * k + j];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) out[3 * i + j] += RI[3 * i + k] * R[3 * j + k];
  return out;
}

/// Angle of the rotation from q0 to q about world axis k (exact for a
/// rotation about that axis alone).
double angleAbout(const Quat& q, const Quat& q0, int k) {
  // q_rel = q * conj(q0)
  const Quat c{q0[0], -q0[1], -q0[2], -q0[3]};
  const Quat r{q[0] * c[0] - q[1] * c[1] - q[2] * c[2] - q[3] * c[3],
               q[0] * c[1] + q[1] * c[0] + q[2] * c[3] - q[3] * c[2],
               q[0] * c[2] - q[1] * c[3] + q[2] * c[0] + q[3] * c[1],
               q[0] * c[3] + q[1] * c[2] - q[2] * c[1] + q[3] * c[0]};
  return 2.0 * std::atan2(r[1 + k], r[0]);
}

}  // namespace

double MotionLaw::displacement(double t) const {
  return velocity * t + amplitude * (std::sin(kTwoPi * frequency * t + phase) - std::sin(phase));
}
double MotionLaw::rate(double t) const {
  return velocity + amplitude * kTwoPi * frequency * std::cos(kTwoPi * frequency * t + phase);
}
double MotionLaw::acceleration(double t) const {
  const double w = kTwoPi * frequency;
  return -amplitude * w * w * std::sin(w * t + phase);
}

Mat3 boxInertia(double mass, const Vec3& s) {
  const double k = mass / 12.0;
  return {k * (s[1] * s[1] + s[2] * s[2]), 0, 0, 0, k * (s[0] * s[0] + s[2] * s[2]), 0, 0, 0,
          k * (s[0] * s[0] + s[1] * s[1])};
}

Mat3 cylinderInertia(double mass, double radius, double length, int axis) {
  const double axial = 0.5 * mass * radius * radius;
  const double lateral = mass * (3.0 * radius * radius + length * length) / 12.0;
  Mat3 I{lateral, 0, 0, 0, lateral, 0, 0, 0, lateral};
  I[4 * axis] = axial;
  return I;
}

struct RigidBody::Impl {
  RigidBodyParams p;
  Quat q0;
  Vec3 x0;
  Vec3 force{}, moment{};
  double t = 0.0;
  petsc::TSHandle ts;
  petsc::VecHandle u;
  std::array<double, kSize> state{};

  /// du/dt of the Newton-Euler equations with the DOF modes.
  void rhs(double time, const double* s, double* f) const {
    const Quat q{s[kQ], s[kQ + 1], s[kQ + 2], s[kQ + 3]};
    const Vec3 w{s[kW], s[kW + 1], s[kW + 2]};
    for (int k = 0; k < 3; ++k) f[kX + k] = s[kV + k];
    // dq/dt = 1/2 (0, w) q
    f[kQ + 0] = 0.5 * (-w[0] * q[1] - w[1] * q[2] - w[2] * q[3]);
    f[kQ + 1] = 0.5 * (w[0] * q[0] + w[1] * q[3] - w[2] * q[2]);
    f[kQ + 2] = 0.5 * (-w[0] * q[3] + w[1] * q[0] + w[2] * q[1]);
    f[kQ + 3] = 0.5 * (w[0] * q[2] - w[1] * q[1] + w[2] * q[0]);
    // Translations.
    for (int k = 0; k < 3; ++k) {
      const Dof& d = p.dofs[static_cast<std::size_t>(k)];
      double a = force[k] / p.mass + p.gravity[k];
      if (d.mode == Dof::Mode::Spring)
        a -= (d.stiffness * (s[kX + k] - x0[k]) + d.damping * s[kV + k]) / p.mass;
      if (d.mode == Dof::Mode::Fixed) a = 0.0;
      if (d.mode == Dof::Mode::Prescribed) a = d.law.acceleration(time);
      f[kV + k] = a;
    }
    // Rotations: I_w dw/dt = M - w x (I_w w), with the constrained rows known.
    const Mat3 Iw = worldInertia(rotation(q), p.inertia);
    const Vec3 Iww = mul(Iw, w);
    const Vec3 gyro = cross(w, Iww);
    Vec3 b{}, known{};
    std::array<bool, 3> free{};
    for (int k = 0; k < 3; ++k) {
      const Dof& d = p.dofs[static_cast<std::size_t>(3 + k)];
      b[k] = moment[k] - gyro[k];
      if (d.mode == Dof::Mode::Spring)
        b[k] -= d.stiffness * angleAbout(q, q0, k) + d.damping * w[k];
      free[k] = d.mode == Dof::Mode::Free || d.mode == Dof::Mode::Spring;
      known[k] = d.mode == Dof::Mode::Prescribed ? d.law.acceleration(time) : 0.0;
    }
    // Reduced system over the free rows: A_ff a_f = b_f - A_fk a_k.
    int idx[3], nf = 0;
    for (int k = 0; k < 3; ++k)
      if (free[k]) idx[nf++] = k;
    double A[3][4] = {};
    for (int r = 0; r < nf; ++r) {
      double rhsr = b[idx[r]];
      for (int k = 0; k < 3; ++k)
        if (!free[k]) rhsr -= Iw[3 * idx[r] + k] * known[k];
      for (int c = 0; c < nf; ++c) A[r][c] = Iw[3 * idx[r] + idx[c]];
      A[r][nf] = rhsr;
    }
    for (int c = 0; c < nf; ++c) {  // Gaussian elimination, partial pivoting (SPD anyway)
      int piv = c;
      for (int r = c + 1; r < nf; ++r)
        if (std::abs(A[r][c]) > std::abs(A[piv][c])) piv = r;
      for (int k = 0; k <= nf; ++k) std::swap(A[c][k], A[piv][k]);
      for (int r = c + 1; r < nf; ++r) {
        const double m = A[r][c] / A[c][c];
        for (int k = c; k <= nf; ++k) A[r][k] -= m * A[c][k];
      }
    }
    double sol[3] = {};
    for (int r = nf - 1; r >= 0; --r) {
      double v = A[r][nf];
      for (int c = r + 1; c < nf; ++c) v -= A[r][c] * sol[c];
      sol[r] = v / A[r][r];
    }
    Vec3 dw = known;
    for (int r = 0; r < nf; ++r) dw[idx[r]] = sol[r];
    for (int k = 0; k < 3; ++k) f[kW + k] = dw[k];
  }

  static PetscErrorCode rhsCallback(TS, PetscReal time, Vec U, Vec F, void* ctx) {
    const Impl* self = static_cast<const Impl*>(ctx);
    const PetscScalar* s = nullptr;
    PetscScalar* f = nullptr;
    PetscCall(VecGetArrayRead(U, &s));
    PetscCall(VecGetArray(F, &f));
    self->rhs(time, s, f);
    PetscCall(VecRestoreArray(F, &f));
    PetscCall(VecRestoreArrayRead(U, &s));
    return 0;
  }

  void pull() {
    const PetscScalar* s = nullptr;
    petsc::check(VecGetArrayRead(u, &s), "VecGetArrayRead");
    for (int k = 0; k < kSize; ++k) state[static_cast<std::size_t>(k)] = s[k];
    petsc::check(VecRestoreArrayRead(u, &s), "VecRestoreArrayRead");
  }
  void push() {
    PetscScalar* s = nullptr;
    petsc::check(VecGetArray(u, &s), "VecGetArray");
    for (int k = 0; k < kSize; ++k) s[k] = state[static_cast<std::size_t>(k)];
    petsc::check(VecRestoreArray(u, &s), "VecRestoreArray");
  }
  Quat quat() const { return {state[kQ], state[kQ + 1], state[kQ + 2], state[kQ + 3]}; }
  Vec3 omega() const { return {state[kW], state[kW + 1], state[kW + 2]}; }
};

RigidBody::RigidBody(const RigidBodyParams& params) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.p = params;
  const auto& p = I.p;
  const std::string who = "rigid body '" + p.name + "'";
  if (!(p.mass > 0.0)) throw Error(who + ": mass must be > 0");
  if (p.substeps < 1) throw Error(who + ": substeps must be >= 1");
  for (int k = 0; k < 3; ++k)
    if (!(p.inertia[4 * k] > 0.0))
      throw Error(who + ": the inertia tensor must be positive definite");
  const double qn =
      std::sqrt(p.orientation[0] * p.orientation[0] + p.orientation[1] * p.orientation[1] +
                p.orientation[2] * p.orientation[2] + p.orientation[3] * p.orientation[3]);
  if (!(qn > 0.0)) throw Error(who + ": the orientation quaternion must not be zero");
  for (int k = 0; k < 4; ++k) I.q0[static_cast<std::size_t>(k)] = p.orientation[k] / qn;
  I.x0 = p.position;
  for (int k = 0; k < 3; ++k) {
    I.state[kX + k] = p.position[k];
    const Dof& dt = p.dofs[static_cast<std::size_t>(k)];
    const Dof& dr = p.dofs[static_cast<std::size_t>(3 + k)];
    I.state[kV + k] = dt.mode == Dof::Mode::Fixed        ? 0.0
                      : dt.mode == Dof::Mode::Prescribed ? dt.law.rate(0.0)
                                                         : p.velocity[k];
    I.state[kW + k] = dr.mode == Dof::Mode::Fixed        ? 0.0
                      : dr.mode == Dof::Mode::Prescribed ? dr.law.rate(0.0)
                                                         : p.angular_velocity[k];
  }
  for (int k = 0; k < 4; ++k) I.state[kQ + k] = I.q0[static_cast<std::size_t>(k)];

  petsc::ensureInitialized();
  using petsc::check;
  check(VecCreateSeq(PETSC_COMM_SELF, kSize, I.u.out()), "VecCreateSeq");
  I.push();
  check(TSCreate(PETSC_COMM_SELF, I.ts.out()), "TSCreate");
  check(TSSetOptionsPrefix(I.ts, p.options_prefix.c_str()), "TSSetOptionsPrefix");
  check(TSSetProblemType(I.ts, TS_NONLINEAR), "TSSetProblemType");
  check(TSSetRHSFunction(I.ts, nullptr, &Impl::rhsCallback, &I), "TSSetRHSFunction");
  // Defaults in code, then the options database: classical RK4, no adaptivity.
  check(TSSetType(I.ts, TSRK), "TSSetType");
  check(TSRKSetType(I.ts, TSRK4), "TSRKSetType");
  TSAdapt adapt = nullptr;
  check(TSGetAdapt(I.ts, &adapt), "TSGetAdapt");
  check(TSAdaptSetType(adapt, TSADAPTNONE), "TSAdaptSetType");
  check(TSSetExactFinalTime(I.ts, TS_EXACTFINALTIME_MATCHSTEP), "TSSetExactFinalTime");
  check(TSSetMaxSteps(I.ts, PETSC_MAX_INT), "TSSetMaxSteps");
  check(TSSetTimeStep(I.ts, 1e-3), "TSSetTimeStep");
  check(TSSetFromOptions(I.ts), "TSSetFromOptions");
}

RigidBody::~RigidBody() = default;

void RigidBody::setLoad(const Vec3& force, const Vec3& moment) {
  impl_->force = force;
  impl_->moment = moment;
}

void RigidBody::advance(double dt) {
  Impl& I = *impl_;
  if (!(dt > 0.0)) throw Error("rigid body '" + I.p.name + "': advance() needs dt > 0");
  using petsc::check;
  check(TSSetTime(I.ts, I.t), "TSSetTime");
  check(TSSetStepNumber(I.ts, 0), "TSSetStepNumber");
  check(TSSetMaxTime(I.ts, I.t + dt), "TSSetMaxTime");
  check(TSSetTimeStep(I.ts, dt / I.p.substeps), "TSSetTimeStep");
  check(TSSolve(I.ts, I.u), "TSSolve");
  I.t += dt;
  I.pull();
  // Back onto the unit sphere, and the prescribed/fixed DOFs exactly on their laws.
  double n = 0.0;
  for (int k = 0; k < 4; ++k) n += I.state[kQ + k] * I.state[kQ + k];
  n = std::sqrt(n);
  for (int k = 0; k < 4; ++k) I.state[kQ + k] /= n;
  for (int k = 0; k < 3; ++k) {
    const Dof& d = I.p.dofs[static_cast<std::size_t>(k)];
    if (d.mode == Dof::Mode::Fixed) I.state[kX + k] = I.x0[k], I.state[kV + k] = 0.0;
    if (d.mode == Dof::Mode::Prescribed)
      I.state[kX + k] = I.x0[k] + d.law.displacement(I.t), I.state[kV + k] = d.law.rate(I.t);
  }
  I.push();
}

double RigidBody::time() const { return impl_->t; }
Vec3 RigidBody::position() const {
  return {impl_->state[kX], impl_->state[kX + 1], impl_->state[kX + 2]};
}
Vec3 RigidBody::velocity() const {
  return {impl_->state[kV], impl_->state[kV + 1], impl_->state[kV + 2]};
}
Vec3 RigidBody::angularVelocity() const { return impl_->omega(); }
std::array<double, 4> RigidBody::orientation() const { return impl_->quat(); }

Vec3 RigidBody::toWorld(const Vec3& bodyPoint) const {
  const Vec3 r = mul(rotation(impl_->quat()), bodyPoint);
  const Vec3 c = position();
  return {c[0] + r[0], c[1] + r[1], c[2] + r[2]};
}

Vec3 RigidBody::velocityAt(const Vec3& p) const {
  const Vec3 c = position(), v = velocity();
  const Vec3 wr = cross(impl_->omega(), {p[0] - c[0], p[1] - c[1], p[2] - c[2]});
  return {v[0] + wr[0], v[1] + wr[1], v[2] + wr[2]};
}

double RigidBody::kineticEnergy() const {
  const Vec3 v = velocity(), w = impl_->omega();
  const Vec3 L = angularMomentum();
  return 0.5 * impl_->p.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) +
         0.5 * (w[0] * L[0] + w[1] * L[1] + w[2] * L[2]);
}

Vec3 RigidBody::angularMomentum() const {
  return mul(worldInertia(rotation(impl_->quat()), impl_->p.inertia), impl_->omega());
}

const RigidBodyParams& RigidBody::params() const { return impl_->p; }

namespace {
constexpr std::size_t kSaved = 1 + kSize + 6;
}  // namespace

std::vector<double> RigidBody::saveState() const {
  const Impl& I = *impl_;
  std::vector<double> s;
  s.reserve(kSaved);
  s.push_back(I.t);
  s.insert(s.end(), I.state.begin(), I.state.end());
  s.insert(s.end(), I.force.begin(), I.force.end());
  s.insert(s.end(), I.moment.begin(), I.moment.end());
  return s;
}

void RigidBody::restoreState(const std::vector<double>& s) {
  Impl& I = *impl_;
  if (s.size() != kSaved)
    throw Error("rigid body '" + I.p.name + "': a saved state has " + std::to_string(kSaved) +
                " numbers, got " + std::to_string(s.size()));
  auto at = s.begin();
  I.t = *at++;
  for (double& x : I.state) x = *at++;
  for (double& x : I.force) x = *at++;
  for (double& x : I.moment) x = *at++;
  I.push();
}

double RigidBody::stableDt() const {
  const Impl& I = *impl_;
  double lambda = 0.0;
  for (int k = 0; k < 6; ++k) {
    const Dof& d = I.p.dofs[static_cast<std::size_t>(k)];
    if (d.mode != Dof::Mode::Spring || !(d.stiffness > 0.0 || d.damping > 0.0)) continue;
    // Inertia of the DOF: the mass, or the moment of inertia about that axis.
    const double m = k < 3 ? I.p.mass : I.p.inertia[static_cast<std::size_t>(4 * (k - 3))];
    const double w2 = d.stiffness / m, c = 0.5 * d.damping / m;
    // Roots of s^2 + 2 c s + w2: |s| = sqrt(w2) when underdamped, else the larger real root.
    const double mag = c * c <= w2 ? std::sqrt(w2) : c + std::sqrt(c * c - w2);
    lambda = std::max(lambda, mag);
  }
  if (lambda == 0.0) return std::numeric_limits<double>::infinity();
  return I.p.substeps * 2.5 / lambda;
}

}  // namespace fsi
