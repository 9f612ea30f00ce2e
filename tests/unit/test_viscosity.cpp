// Artificial viscosity (6)-(7) on hand-computed pairs.
#include <gtest/gtest.h>

#include <sph/Viscosity.hpp>

namespace {

TEST(ArtificialViscosity, ApproachingPair) {
  // h = 0.1, v.x = -0.5, x^2 = 0.01, c = 20, rho = 1000, Q1 = 0.1, Q2 = 0.05:
  // mu = 0.1 * -0.5 / (0.01 + 0.01 * 0.01) = -4.95049504950495
  // Pi = (-0.05 * 20 * mu + 0.1 * mu^2) / 1000
  //    = (4.95049504950495 + 2.45074012351730) / 1000 = 7.40123517302225e-3
  EXPECT_NEAR(sph::avMu(0.1, -0.5, 0.01), -4.95049504950495, 1e-13);
  EXPECT_NEAR(sph::artificialViscosity(0.1, 0.05, 0.1, -0.5, 0.01, 20.0, 1000.0),
              7.40123517302225e-3, 1e-16);
}

TEST(ArtificialViscosity, LinearAndQuadraticTermsSeparately) {
  // Q1 = 0: Pi = -Q2 c mu / rho = 0.05 * 20 * 4.95049504950495 / 1000.
  EXPECT_NEAR(sph::artificialViscosity(0.0, 0.05, 0.1, -0.5, 0.01, 20.0, 1000.0),
              4.95049504950495e-3, 1e-16);
  // Q2 = 0: Pi = Q1 mu^2 / rho, independent of c.
  EXPECT_NEAR(sph::artificialViscosity(0.1, 0.0, 0.1, -0.5, 0.01, 999.0, 1000.0),
              2.45074012351730e-3, 1e-16);
}

TEST(ArtificialViscosity, RecedingPairIsFree) {
  EXPECT_EQ(sph::artificialViscosity(0.1, 0.05, 0.1, 0.5, 0.01, 20.0, 1000.0), 0.0);
  EXPECT_EQ(sph::artificialViscosity(0.1, 0.05, 0.1, 0.0, 0.01, 20.0, 1000.0), 0.0);
}

}  // namespace
