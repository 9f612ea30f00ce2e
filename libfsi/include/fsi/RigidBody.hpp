#pragma once
/// \file RigidBody.hpp
/// A rigid body with six degrees of freedom: Newton-Euler equations with
/// the orientation as a unit quaternion, integrated by a PETSc TS (options
/// prefix `structure_` by default, so -structure_ts_type etc. work).
///
/// Frames: positions, velocities, forces and moments are in the world frame;
/// moments are about the centre of mass. Rotational DOFs are rotations about
/// the world axes x, y, z.
#include <array>
#include <memory>
#include <string>
#include <vector>

namespace fsi {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  ///< row-major

/// u(t) = V t + A (sin(2 pi f t + phase) - sin(phase)): the displacement of a
/// prescribed DOF from its initial value (for rotations: the angle).
struct MotionLaw {
  double velocity = 0.0;   ///< V [m/s or rad/s]
  double amplitude = 0.0;  ///< A [m or rad]
  double frequency = 0.0;  ///< f [Hz]
  double phase = 0.0;      ///< [rad]
  double displacement(double t) const;
  double rate(double t) const;
  double acceleration(double t) const;
};

struct Dof {
  enum class Mode {
    Free,        ///< moved by the loads
    Fixed,       ///< held at its initial value
    Prescribed,  ///< follows `law`
    Spring       ///< loads plus -stiffness (u - u0) - damping du/dt
  };
  Mode mode = Mode::Free;
  double stiffness = 0.0;  ///< [N/m] or [N m/rad]
  double damping = 0.0;    ///< [N s/m] or [N m s/rad]
  MotionLaw law;
};

struct RigidBodyParams {
  std::string name = "body";
  double mass = 0.0;  ///< [kg], > 0
  Mat3 inertia{};     ///< about the centre of mass, body axes [kg m^2]
  Vec3 position{};    ///< centre of mass [m]
  std::array<double, 4> orientation{1.0, 0.0, 0.0,
                                    0.0};  ///< unit quaternion (w, x, y, z), body to world
  Vec3 velocity{};                         ///< [m/s]
  Vec3 angular_velocity{};                 ///< world frame [rad/s]
  Vec3 gravity{};                          ///< [m/s^2]
  std::array<Dof, 6> dofs{};               ///< translations x, y, z; rotations about x, y, z
  std::string options_prefix = "structure_";
  int substeps = 1;  ///< TS steps per advance()
};

/// Inertia tensor of a homogeneous box (edges along the body axes).
Mat3 boxInertia(double mass, const Vec3& size);
/// Inertia tensor of a homogeneous cylinder whose axis is body axis `axis`.
Mat3 cylinderInertia(double mass, double radius, double length, int axis);

class RigidBody {
 public:
  explicit RigidBody(const RigidBodyParams& params);
  ~RigidBody();
  RigidBody(const RigidBody&) = delete;
  RigidBody& operator=(const RigidBody&) = delete;

  /// The load held constant during the next advance(): force and moment
  /// about the centre of mass, world frame (gravity is added by the body).
  void setLoad(const Vec3& force, const Vec3& moment);
  /// Advances the body by dt (substeps TS steps).
  void advance(double dt);

  double time() const;
  Vec3 position() const;
  Vec3 velocity() const;
  Vec3 angularVelocity() const;
  std::array<double, 4> orientation() const;
  /// A point given in body coordinates (relative to the centre of mass), in the world.
  Vec3 toWorld(const Vec3& bodyPoint) const;
  /// Velocity of the body point now at world position p.
  Vec3 velocityAt(const Vec3& p) const;
  double kineticEnergy() const;
  /// Angular momentum about the centre of mass, world frame.
  Vec3 angularMomentum() const;
  const RigidBodyParams& params() const;

  /// The body's state: time, position, orientation, velocity, angular
  /// velocity and the load set for the next advance (20 numbers).
  std::vector<double> saveState() const;
  /// Puts back a state saveState() returned (the next advance() then gives
  /// what it gave after that save, bit for bit).
  void restoreState(const std::vector<double>& state);
  /// The largest dt one advance() takes stably with the default classical
  /// RK4: substeps * 2.5 / |lambda|, lambda the stiffest spring DOF's
  /// eigenvalue (|lambda| = sqrt(k/m), or its overdamped root); infinite
  /// without springs. RK4's stability region reaches |lambda dt| = 2.78 on
  /// the negative real axis and 2.83 on the imaginary one.
  double stableDt() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fsi
