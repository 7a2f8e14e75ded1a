// Fixed-step integrators, templated on the scalar and the state size.
//
// RK4 is the default (docs/model.md, "Integration"). f takes the time, so an input that is a known
// function of time (the driver's steering) is evaluated at the stage times, while sampled inputs
// (controller commands, road friction) are held over the step (zero-order hold) by the caller. The
// accuracy of the default 1 ms step against a 10x smaller one is measured in
// tests/model/integrator_test.cc.
#pragma once

#include <array>
#include <cstddef>

namespace yawlab {

// One classical Runge-Kutta step of x_dot = f(t, x) from time t, whose first stage
// k1 = f(t, x) the caller has already evaluated (the simulator evaluates it anyway, for the
// measurements at the step start). f(t, const std::array&, std::array*) fills the derivative.
template <class T, std::size_t N, class F>
void Rk4StepFromK1(F&& f, const T& t, const T& dt, const std::array<T, N>& k1,
                   std::array<T, N>* x) {
  std::array<T, N> k2, k3, k4, tmp;
  const T half = T(0.5) * dt;
  for (std::size_t i = 0; i < N; ++i) tmp[i] = (*x)[i] + half * k1[i];
  f(t + half, tmp, &k2);
  for (std::size_t i = 0; i < N; ++i) tmp[i] = (*x)[i] + half * k2[i];
  f(t + half, tmp, &k3);
  for (std::size_t i = 0; i < N; ++i) tmp[i] = (*x)[i] + dt * k3[i];
  f(t + dt, tmp, &k4);
  const T sixth = dt / T(6.0);
  for (std::size_t i = 0; i < N; ++i) {
    (*x)[i] += sixth * (k1[i] + T(2.0) * (k2[i] + k3[i]) + k4[i]);
  }
}

// One classical Runge-Kutta step of x_dot = f(t, x) from time t.
template <class T, std::size_t N, class F>
void Rk4Step(F&& f, const T& t, const T& dt, std::array<T, N>* x) {
  std::array<T, N> k1;
  f(t, *x, &k1);
  Rk4StepFromK1(f, t, dt, k1, x);
}

// One explicit Euler step: the yardstick for integrator comparisons, not for production runs.
template <class T, std::size_t N, class F>
void EulerStep(F&& f, const T& t, const T& dt, std::array<T, N>* x) {
  std::array<T, N> k;
  f(t, *x, &k);
  for (std::size_t i = 0; i < N; ++i) (*x)[i] += dt * k[i];
}

}  // namespace yawlab
