#pragma once
/// \file Structure.hpp
/// What the coupler needs of a structure, whatever solves it: a rigid body
/// on PETSc (RigidStructure), an elastic solid (ElasticStructure), an
/// external structural code next.
///
/// A structure meets the fluid at its interface points: the boundary
/// particles the fluid sees (kind Structure), one per point, at the
/// structure's side of the interface. The coupler places those particles
/// where the structure says its points are, and hands the structure the
/// forces the fluid puts on them.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace fsi {

using Vec3 = std::array<double, 3>;

/// The interface points' kinematics at a structure's time(), indexed by
/// point. In 2D the z components are zero.
struct InterfaceState {
  std::vector<Vec3> position;  ///< [m]
  std::vector<Vec3> velocity;  ///< [m/s]
  /// The modified dynamic boundary's ghost offset of each point (its
  /// mirror node across the structure's surface, minus the point) [m];
  /// zero where the point has none.
  std::vector<Vec3> ghost;
};

/// The fluid's forces on the interface points from one rate evaluation,
/// listed in the order the fluid holds its particles: entry k acts on point
/// point[k], at position[k] where the fluid evaluated it, split into the
/// pressure part and the viscous part (artificial plus laminar viscosity)
/// [N; N/m in 2D]. A point the fluid no longer holds (carried out of the
/// domain) has no entry. Summing in this order reproduces the fluid's own
/// sums bit for bit.
struct InterfaceLoads {
  std::vector<std::size_t> point;
  std::vector<Vec3> position;
  std::vector<Vec3> pressure, viscous;
  std::size_t size() const { return point.size(); }
  void clear() {
    point.clear();
    position.clear();
    pressure.clear();
    viscous.clear();
  }
};

class Structure {
 public:
  virtual ~Structure() = default;

  virtual const std::string& name() const = 0;
  /// The interface points at time 0: their positions, which the fluid's
  /// particles start at, and their ghost offsets (see InterfaceState).
  virtual const std::vector<Vec3>& referencePoints() const = 0;
  virtual const std::vector<Vec3>& referenceGhosts() const = 0;
  /// The interface points' positions, velocities and ghost offsets at time().
  virtual void interfaceState(InterfaceState& out) const = 0;
  /// The fluid's forces, held constant during the following advance()s.
  virtual void setLoads(const InterfaceLoads& loads) = 0;
  /// Advances the structure from time() to time() + dt.
  virtual void advance(double dt) = 0;
  virtual double time() const = 0;
  /// The largest dt one advance() takes stably; infinite when there is no
  /// limit. The coupler sub-cycles a structure whose limit is below the
  /// fluid's dt.
  virtual double stableDt() const = 0;
  /// The point the coupler reports resultant moments about (a rigid body:
  /// its centre of mass) at time().
  virtual Vec3 loadReference() const = 0;
  /// Whether the structure occupies reference point x at time 0 (the
  /// fluid's particles there are not created). Structures whose shape the
  /// case gives otherwise (rigid bodies) answer false.
  virtual bool covers(const Vec3& x) const {
    (void)x;
    return false;
  }

  /// The structure's whole state (time included) as numbers: restoreState()
  /// of a saved state puts the structure back exactly, so that a step can
  /// be repeated (implicit coupling) or a run restarted.
  using State = std::vector<double>;
  virtual State saveState() const = 0;
  virtual void restoreState(const State& state) = 0;
};

}  // namespace fsi
