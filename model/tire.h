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

// Forces of one tire at slip ratio lambda (clamped to [-1, 1]), tan of the slip angle, normal load
// F_z >= 0 and friction mu, with vehicle speed vx_mps in the friction reduction factor.
template <class T>
TireForces<T> DugoffForces(const DugoffParams<T>& tire, T lambda, const T& tan_alpha,
                           const T& normal_load_N, const T& mu, const T& vx_mps) {
  using std::abs;
  using std::sqrt;
  if (lambda > T(1.0)) lambda = T(1.0);
  if (lambda < T(-1.0)) lambda = T(-1.0);
  const T abs_lambda = abs(lambda);
  const T c_lambda = tire.longitudinal_stiffness_N * lambda;
  const T c_alpha = tire.cornering_stiffness_N_per_rad * tan_alpha;
  const T combined_N = sqrt(c_lambda * c_lambda + c_alpha * c_alpha +
                            T(kDugoffForceEpsilon_N * kDugoffForceEpsilon_N));
  T reduction = T(1.0) - tire.road_adhesion_reduction_s_per_m * abs(vx_mps) *
                             sqrt(lambda * lambda + tan_alpha * tan_alpha +
                                  T(kDugoffSlipEpsilon * kDugoffSlipEpsilon));
  if (reduction < T(0.0)) reduction = T(0.0);
  const T q = mu * normal_load_N * reduction / (T(2.0) * combined_N);  // s / (1 - |lambda|)
  const T s = q * (T(1.0) - abs_lambda);
  // factor = f(s) / (1 - |lambda|); in the saturated branch s >= 1 keeps 1 - |lambda| > 0.
  const T factor = s < T(1.0) ? q * (T(2.0) - s) : T(1.0) / (T(1.0) - abs_lambda);
  return {c_lambda * factor, c_alpha * factor};
}

}  // namespace yawlab
