#pragma once
/// \file BodyParticles.hpp
/// Bodies given by shape (a case file's [[body]] blocks) and the fluid's
/// particle set with them: each body's volume near its surface carries
/// boundary particles (kind Structure) on the fluid's lattice, and the
/// fluid where a body is, is not created.
#include <array>
#include <fsi/RigidBody.hpp>
#include <fsi/Structure.hpp>
#include <memory>
#include <optional>
#include <sph/Geometry.hpp>
#include <sph/Params.hpp>
#include <sph/Particles.hpp>
#include <string>
#include <vector>

namespace fsi {

struct BodySpec {
  enum class Shape {
    Box,      ///< `box` (edges along the axes)
    Cylinder  ///< `centre`, `radius`, `length` along axis `axis` (2D: a disc)
  };
  std::string name = "body";
  Shape shape = Shape::Box;
  sph::Box box;
  Vec3 centre{};
  double radius = 0.0;
  double length = 0.0;
  int axis = 2;
  double density = 0.0;         ///< [kg/m^3]: mass and inertia from the shape (2D: per metre)
  std::optional<double> mass;   ///< or given [kg; kg/m in 2D]
  std::optional<Mat3> inertia;  ///< or given, about the centre of mass [kg m^2]
  int layers = 3;               ///< particle layers under the surface
  std::array<Dof, 6> dofs{};    ///< 2D: z and the rotations about x, y are fixed
  int substeps = 1;             ///< structure steps per fluid step
  std::string options_prefix = "structure_";
};

/// Coordinate lo + (i + 1/2) dp of lattice site i. It is computed in one
/// place and never inlined, so that every caller gets the same bits whatever
/// FMA contraction the target allows: a rigid body's particles and those of
/// an external structure of the same shape coincide exactly.
double latticeCoordinate(double lo, long i, double dp);

/// A body's interface points: the lattice sites of spacing dp aligned with
/// its box (or centred on its cylinder) between dp/2 and dp/2 + `layers`
/// spacings under its surface (the outer layer dp/2 inside it, as a
/// wall's), symmetric about its centre, and the mDBC ghost offset of each
/// (twice the vector to the nearest point of the surface).
struct BodyPoints {
  std::vector<Vec3> position, ghost;
};
template <int D>
BodyPoints bodyPoints(const BodySpec& body, double dp);

/// The rigid-body parameters of a body (mass and inertia from its shape
/// unless given; 2D: per metre of depth, moving in the x-y plane).
template <int D>
RigidBodyParams rigidBodyParams(const BodySpec& body, const sph::CaseParams& fluid);

/// The rigid structure of a body: its parameters and its interface points.
template <int D>
std::unique_ptr<Structure> makeRigidStructure(const BodySpec& body, const sph::CaseParams& fluid);

/// The case's particles less the fluid inside any body, then each
/// structure's interface points as particles of kind Structure (group k for
/// structures[k], the fluid's particle mass, and the walls' initial density
/// sph::boundaryRestDensity: hydrostatic under the water, so a submerged
/// body starts in balance with the water around it). Ids are 0..N-1 in
/// that order, so the structure particles come last, in point order.
template <int D>
sph::Particles<D> particlesWithBodies(const sph::CaseParams& fluid,
                                      const std::vector<BodySpec>& bodies,
                                      const std::vector<std::unique_ptr<Structure>>& structures);

/// The fluid sites each structure takes the place of (the fluid's
/// particles there are not created; particlesWithBodies): per structure,
/// the bodies first (structures[k] of bodies[k]), then the others.
template <int D>
std::vector<std::size_t> displacedFluid(const sph::CaseParams& fluid,
                                        const std::vector<BodySpec>& bodies,
                                        const std::vector<const Structure*>& structures);

}  // namespace fsi
