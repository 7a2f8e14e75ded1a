// Integrators (model/integrator.h) on ODEs with known solutions. The 8-DOF accuracy at the
// default step is in tests/control/simulator_test.cc (it needs the whole run).
#include "model/integrator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace yawlab {
namespace {

// x' = A x with a lightly damped oscillator (the shape of the yaw/sideslip mode) plus a forcing
// term in t, so the stage times matter.
void Oscillator(double t, const std::array<double, 2>& x, std::array<double, 2>* d) {
  const double wn = 8.0, zeta = 0.3;
  (*d)[0] = x[1];
  (*d)[1] = -wn * wn * x[0] - 2 * zeta * wn * x[1] + std::sin(3.0 * t);
}

double ErrorAt(double dt, bool rk4) {
  std::array<double, 2> x{1.0, 0.0}, ref{1.0, 0.0};
  const double end = 2.0;
  const int n = static_cast<int>(std::lround(end / dt));
  for (int k = 0; k < n; ++k) {
    if (rk4) {
      Rk4Step(Oscillator, k * dt, dt, &x);
    } else {
      EulerStep(Oscillator, k * dt, dt, &x);
    }
  }
  const double fine = 1e-5;
  for (int k = 0; k < static_cast<int>(std::lround(end / fine)); ++k) {
    Rk4Step(Oscillator, k * fine, fine, &ref);
  }
  return std::abs(x[0] - ref[0]);
}

TEST(Integrator, Rk4IsFourthOrderAndUsesStageTimes) {
  const double e1 = ErrorAt(1e-2, true), e2 = ErrorAt(5e-3, true);
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.3);  // halving the step divides the error by ~16
}

TEST(Integrator, EulerIsFirstOrder) {
  const double e1 = ErrorAt(1e-3, false), e2 = ErrorAt(5e-4, false);
  EXPECT_NEAR(std::log2(e1 / e2), 1.0, 0.1);
}

TEST(Integrator, Rk4IsExactForACubicInTime) {
  // x' = 3 t^2 has x = t^3: RK4 (Simpson's rule for a pure quadrature) is exact.
  std::array<double, 1> x{0.0};
  const auto f = [](double t, const std::array<double, 1>&, std::array<double, 1>* d) {
    (*d)[0] = 3 * t * t;
  };
  for (int k = 0; k < 10; ++k) Rk4Step(f, 0.1 * k, 0.1, &x);
  EXPECT_NEAR(x[0], 1.0, 1e-14);
}

}  // namespace
}  // namespace yawlab
