// Murnaghan EOS (1), its inverse, and the sound-speed rule (2).
#include <gtest/gtest.h>

#include <cmath>
#include <sph/Eos.hpp>

namespace {

sph::FluidParams water(double c0) {
  sph::FluidParams f;
  f.sound.c0 = c0;
  return f;
}

TEST(Eos, PressureAndInverse) {
  const sph::Murnaghan e = sph::makeEos(water(20.0));
  EXPECT_DOUBLE_EQ(e.pressure(e.rho0), 0.0);
  // Round trip p -> rho -> p: a few ulps of k0 (pow and x^7 each cost ~1 ulp).
  for (double p : {-1e4, -10.0, 0.0, 1.0, 1e3, 5e4, 1e6}) {
    const double rho = e.density(p);
    EXPECT_NEAR(e.pressure(rho), p, 1e-12 * e.k0) << p;
  }
  // Eq. (1) written out.
  EXPECT_NEAR(e.pressure(1010.0), e.k0 * (std::pow(1.01, 7.0) - 1.0), 1e-12 * e.k0);
}

TEST(Eos, SoundSpeedRule) {
  const sph::Murnaghan e = sph::makeEos(water(20.0));
  EXPECT_NEAR(e.c0(), 20.0, 1e-12);
  EXPECT_NEAR(e.k0, 1000.0 * 400.0 / 7.0, 1e-9);  // k0 = rho0 c0^2 / gamma
  // c = sqrt(dp/drho): central difference, O(d^2) error ~ 1e-9 relative.
  for (double rho : {995.0, 1000.0, 1030.0}) {
    const double d = 1e-4;
    const double fd = (e.pressure(rho + d) - e.pressure(rho - d)) / (2 * d);
    EXPECT_NEAR(e.soundSpeed(rho), std::sqrt(fd), 1e-7 * e.soundSpeed(rho));
  }
  sph::FluidParams f;
  f.sound.max_velocity = 3.0;  // c0 = 10 v_max
  EXPECT_NEAR(sph::makeEos(f).c0(), 30.0, 1e-12);
  sph::FluidParams g;
  g.sound.k0 = 2.2e5;
  EXPECT_DOUBLE_EQ(sph::makeEos(g).k0, 2.2e5);
  EXPECT_NEAR(sph::makeEos(g).c0(), std::sqrt(7.0 * 2.2e5 / 1000.0), 1e-12);
}

TEST(Eos, GeneralGammaMatchesPow) {
  sph::Murnaghan a{1000.0, 1e5, 7.0}, b{1000.0, 1e5, 7.0 + 1e-13};
  // gamma = 7 uses products; a gamma 1e-13 away uses pow: same to ~1e-12 of k0.
  for (double rho : {990.0, 1000.0, 1050.0}) {
    EXPECT_NEAR(a.pressure(rho), b.pressure(rho), 1e-11 * a.k0);
    EXPECT_NEAR(a.soundSpeed(rho), b.soundSpeed(rho), 1e-11 * a.c0());
  }
}

TEST(Eos, NeedsExactlyOneSoundSpec) {
  sph::FluidParams f;
  EXPECT_THROW(sph::makeEos(f), sph::Error);
  f.sound.c0 = 10.0;
  f.sound.k0 = 1e5;
  EXPECT_THROW(sph::makeEos(f), sph::Error);
}

}  // namespace
