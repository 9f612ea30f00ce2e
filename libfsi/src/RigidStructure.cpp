#include <fsi/Error.hpp>
#include <fsi/RigidStructure.hpp>

namespace fsi {

void accumulateLoads(const std::vector<Vec3>& points, const std::vector<Vec3>& forces,
                     const Vec3& ref, Vec3& force, Vec3& moment) {
  force = {0, 0, 0};
  moment = {0, 0, 0};
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 r{points[i][0] - ref[0], points[i][1] - ref[1], points[i][2] - ref[2]};
    addLoad(r, forces[i], force, moment);
  }
}

RigidStructure::RigidStructure(const RigidBodyParams& body, std::vector<Vec3> points,
                               std::vector<Vec3> ghosts)
    : body_(body), points_(std::move(points)), ghosts_(std::move(ghosts)) {
  if (ghosts_.size() != points_.size())
    throw Error("rigid body '" + body.name + "': one ghost offset per interface point");
  const Vec3 c = body_.position();
  local_.resize(points_.size());
  localGhost_.resize(points_.size());
  for (std::size_t k = 0; k < points_.size(); ++k)
    for (int d = 0; d < 3; ++d) {
      local_[k][d] = points_[k][d] - c[d];
      localGhost_[k][d] = local_[k][d] + ghosts_[k][d];
    }
}

void RigidStructure::interfaceState(InterfaceState& out) const {
  const std::size_t n = points_.size();
  out.position.resize(n);
  out.velocity.resize(n);
  out.ghost.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 x = body_.toWorld(local_[k]);
    const Vec3 g = body_.toWorld(localGhost_[k]);  // the ghost node turns with the body
    out.position[k] = x;
    out.velocity[k] = body_.velocityAt(x);
    for (int d = 0; d < 3; ++d) out.ghost[k][d] = g[d] - x[d];
  }
}

void RigidStructure::setLoads(const InterfaceLoads& loads) {
  const Vec3 c = body_.position();
  Vec3 fp, mp, fv, mv;
  accumulateLoads(loads.position, loads.pressure, c, fp, mp);
  accumulateLoads(loads.position, loads.viscous, c, fv, mv);
  Vec3 f, m;
  for (int d = 0; d < 3; ++d) {
    f[d] = fp[d] + fv[d];
    m[d] = mp[d] + mv[d];
  }
  body_.setLoad(f, m);
}

}  // namespace fsi
