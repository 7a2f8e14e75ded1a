// Dugoff tire model (paper eqs. 12-14), templated on the scalar.
//
//   F_s = C_alpha * tan(alpha) / (1 - |lambda|) * f(s)
//   F_t = C_lambda * lambda    / (1 - |lambda|) * f(s)
//   s   = mu*F_z*(1 - eps_r*v_x*sqrt(lambda^2 + tan^2 alpha)) * (1 - |lambda|)
//         / (2*sqrt(C_lambda^2*lambda^2 + C_alpha^2*tan^2 alpha))
//   f(s) = s*(2 - s) for s < 1, else 1.
//
// [decision] (docs/model.md, "Modelling decisions") |lambda| in the factors (1 - |lambda|): the
// paper writes 1 - lambda, which breaks for braking (lambda < 0). The friction reduction factor (1
// - eps_r*v_x*...) is kept and floored at 0 (it would turn negative, reversing the force, only
// beyond ~70 deg of slip angle at 80 km/h).
//
// Numerics: f(s)/(1 - |lambda|) is evaluated as q*(2 - s) with q = s/(1 - |lambda|), so a locked
// wheel (lambda = -1) is finite; the two square roots carry named epsilons so that zero slip (the
// initial straight run) has a derivative under ceres::Jet.
#pragma once

#include <cmath>

#include "model/lanes.h"
#include "model/vehicle_params.h"

namespace yawlab {

// Smallest combined slip force (N) under the square root: far below any force that matters.
inline constexpr double kDugoffForceEpsilon_N = 1.0;
// Smallest combined slip under the square root of the friction reduction factor.
inline constexpr double kDugoffSlipEpsilon = 1e-9;

template <class T>
struct TireForces {
  T longitudinal_N;  // F_t, wheel frame, > 0 driving
  T lateral_N;       // F_s (steady state), wheel frame, > 0 to the right (SAE y)
};

template <class T>
struct DugoffParams {
  T cornering_stiffness_N_per_rad;
  T longitudinal_stiffness_N;
  T road_adhesion_reduction_s_per_m;
};

// The tire of one axle of the vehicle (front: the steered axle).
template <class T>
DugoffParams<T> AxleTire(const VehicleParams<T>& p, bool front) {
  return front
             ? DugoffParams<T>{p.front_cornering_stiffness_N_per_rad,
                               p.front_longitudinal_stiffness_N, p.road_adhesion_reduction_s_per_m}
             : DugoffParams<T>{p.rear_cornering_stiffness_N_per_rad,
                               p.rear_longitudinal_stiffness_N, p.road_adhesion_reduction_s_per_m};
}

// What the Dugoff forces of one tire need of its slips alone: a caller that solves for mu at fixed
// slips (the friction estimator's bisection) computes it once.
template <class T>
struct DugoffSlipTerms {
  T abs_lambda;  // |lambda|, lambda clamped to [-1, 1]
  T c_lambda;    // C_lambda * lambda
  T c_alpha;     // C_alpha * tan(alpha)
  T combined_N;  // sqrt(c_lambda^2 + c_alpha^2), regularised
  T reduction;   // the friction reduction factor 1 - e_r * vx * sqrt(lambda^2 + tan^2), >= 0
};

// The slip terms of one tire at slip ratio lambda (clamped to [-1, 1]), tan of the slip angle, with
// vehicle speed vx_mps in the friction reduction factor. L: a lane of scalar T, one tire or two
// (model/lanes.h).
template <class L, class T>
DugoffSlipTerms<L> DugoffSlips(const DugoffParams<T>& tire, L lambda, const L& tan_alpha,
                               const T& vx_mps) {
  using std::abs;
  lambda = Choose(
      lambda > T(1.0), [] { return Broadcast<L>(T(1.0)); }, [&] { return lambda; });
  lambda = Choose(
      lambda < T(-1.0), [] { return Broadcast<L>(T(-1.0)); }, [&] { return lambda; });
  DugoffSlipTerms<L> s{LaneAbs(lambda), tire.longitudinal_stiffness_N * lambda,
                       tire.cornering_stiffness_N_per_rad * tan_alpha, L{}, L{}};
  s.combined_N = LaneSqrt(s.c_lambda * s.c_lambda + s.c_alpha * s.c_alpha +
                          T(kDugoffForceEpsilon_N * kDugoffForceEpsilon_N));
  s.reduction = T(1.0) - tire.road_adhesion_reduction_s_per_m * abs(vx_mps) *
                             LaneSqrt(lambda * lambda + tan_alpha * tan_alpha +
                                      T(kDugoffSlipEpsilon * kDugoffSlipEpsilon));
  s.reduction = Choose(
      s.reduction < T(0.0), [] { return L{}; }, [&] { return s.reduction; });
  return s;
}

// Forces of one tire (a lane L of them) with slip terms `slip` at normal load F_z >= 0 and
// friction mu.
template <class L>
TireForces<L> DugoffForcesAt(const DugoffSlipTerms<L>& slip, const L& normal_load_N, const L& mu) {
  using S = typename LaneScalar<L>::type;
  const L q = mu * normal_load_N * slip.reduction / (S(2.0) * slip.combined_N);  // s/(1-|lambda|)
  const L s = q * (S(1.0) - slip.abs_lambda);
  // factor = f(s) / (1 - |lambda|); in the saturated branch s >= 1 keeps 1 - |lambda| > 0.
  const L factor = Choose(
      s < S(1.0), [&] { return L(q * (S(2.0) - s)); },
      [&] { return L(S(1.0) / (S(1.0) - slip.abs_lambda)); });
  return {slip.c_lambda * factor, slip.c_alpha * factor};
}

// Forces of one tire (a lane L of them) at slip ratio lambda (clamped to [-1, 1]), tan of the slip
// angle, normal load F_z >= 0 and friction mu, with vehicle speed vx_mps in the friction reduction
// factor.
template <class L, class T>
TireForces<L> DugoffForces(const DugoffParams<T>& tire, L lambda, const L& tan_alpha,
                           const L& normal_load_N, const L& mu, const T& vx_mps) {
  return DugoffForcesAt(DugoffSlips(tire, lambda, tan_alpha, vx_mps), normal_load_N, mu);
}

}  // namespace yawlab
