/// \file SolidResults.cpp
/// What the elastic solid gives back between its steps: nodal strain and
/// stress, its energies, and its whole state (save and restore).
#include "ElasticSolidImpl.hpp"

namespace fsi {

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

}  // namespace fsi
