#pragma once
/// \file RigidStructure.hpp
/// A rigid body as a coupled structure: its interface points move rigidly
/// with it, and the fluid's forces on them sum into one force and one
/// moment about its centre of mass (the conservative map: totals kept
/// exactly, the points entering only through the moment arms).
#include <fsi/RigidBody.hpp>
#include <fsi/Structure.hpp>
#include <string>
#include <vector>

namespace fsi {

/// Adds the force f acting at arm r from a reference point to force and
/// moment (about that point).
inline void addLoad(const Vec3& r, const Vec3& f, Vec3& force, Vec3& moment) {
  for (int d = 0; d < 3; ++d) force[d] += f[d];
  moment[0] += r[1] * f[2] - r[2] * f[1];
  moment[1] += r[2] * f[0] - r[0] * f[2];
  moment[2] += r[0] * f[1] - r[1] * f[0];
}

/// Sums per-point forces into force and moment about `ref`, in the order given.
void accumulateLoads(const std::vector<Vec3>& points, const std::vector<Vec3>& forces,
                     const Vec3& ref, Vec3& force, Vec3& moment);

class RigidStructure final : public Structure {
 public:
  /// points: the interface points' positions at time 0 (world frame);
  /// ghosts: their mDBC ghost offsets (zero for none), same length.
  RigidStructure(const RigidBodyParams& body, std::vector<Vec3> points, std::vector<Vec3> ghosts);

  const std::string& name() const override { return body_.params().name; }
  const std::vector<Vec3>& referencePoints() const override { return points_; }
  const std::vector<Vec3>& referenceGhosts() const override { return ghosts_; }
  void interfaceState(InterfaceState& out) const override;
  void setLoads(const InterfaceLoads& loads) override;
  void advance(double dt) override { body_.advance(dt); }
  double time() const override { return body_.time(); }
  double stableDt() const override { return body_.stableDt(); }
  Vec3 loadReference() const override { return body_.position(); }
  State saveState() const override { return body_.saveState(); }
  void restoreState(const State& state) override { body_.restoreState(state); }

  const RigidBody& body() const { return body_; }

 private:
  RigidBody body_;
  std::vector<Vec3> points_, ghosts_;
  std::vector<Vec3> local_, localGhost_;  ///< body coordinates of each point and its ghost node
};

}  // namespace fsi
