// The fit's integration, templated like the model (double for simulations, ceres::Jet for
// derivatives): a trace's rows stepped by the one RK4 on the one Derivative (IntegrateRows), the
// channel values the residuals compare, and a segment start's state from its unknowns (the first
// segment's fast states relaxed, RelaxFastStates). Internal: tuning/fit.cc only.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "model/dynamics.h"
#include "model/integrator.h"
#include "model/state.h"
#include "model/units.h"
#include "model/vehicle_params.h"
#include "tuning/fit.h"
#include "tuning/fit_inputs.h"
#include "tuning/fit_internal.h"
#include "tuning/fit_problem.h"

namespace yawlab::fit_internal {

template <class T>
T ChannelValue(int channel, const State<T>& x, const VehicleOutputs<T>& out) {
  using std::atan2;
  switch (ChannelAt(channel)) {
    case FitChannel::kYawRate:
      return x[kR];
    case FitChannel::kAy:
      return out.ay_mps2;
    case FitChannel::kBeta:
      return atan2(x[kVy], x[kVx]);
    case FitChannel::kRoll:
      return x[kPhi];
    case FitChannel::kOmegaFl:
    case FitChannel::kOmegaFr:
    case FitChannel::kOmegaRl:
    case FitChannel::kOmegaRr:
      return x[kOmega + (channel - static_cast<int>(FitChannel::kOmegaFl))];
    case FitChannel::kVx:
      return x[kVx];
    case FitChannel::kAx:
      return out.ax_mps2;
  }
  return T(0.0);
}

// The state at row `row` from the unknowns z over `slots` (the other states 0; in
// prescribed-speed mode vx is the measured speed).
template <class T>
State<T> StateFromZ(const PreparedTrace& tr, const std::vector<StateSlot>& slots, int row,
                    const T* z) {
  State<T> x;
  x.fill(T(0.0));
  if (!tr.torques) x[kVx] = T(tr.trace->vx_mps[row]);
  for (size_t j = 0; j < slots.size(); ++j) x[slots[j].index] = z[j] * T(slots[j].scale);
  return x;
}

inline std::vector<double> ZFromState(const std::vector<StateSlot>& slots, const Stated& x) {
  std::vector<double> z(slots.size());
  for (size_t j = 0; j < slots.size(); ++j) z[j] = x[slots[j].index] / slots[j].scale;
  return z;
}

// Road-wheel radians per unit of the trace's steering column (road wheel, or steering wheel in
// deg).
template <class T>
T SteerScale(const FitTrace& f, const VehicleParams<T>& p) {
  return f.steer_is_road_wheel ? T(1.0) : T(kPi / 180.0) / p.steering_ratio;
}

// The road-wheel angle commanded at t_s: the column delayed by the actuator's delay when that is
// in play, else `column_at_t` (the column's value at t_s), times `scale` (SteerScale).
template <class T>
T CommandedSteer(const PreparedTrace& tr, const VehicleParams<T>& p, const T& scale, double t_s,
                 double column_at_t) {
  const FitTrace& f = *tr.trace;
  return tr.steer_delay ? scale * DelayedSteer(f.t_s, f.steer, t_s, p.steering_delay_s)
                        : scale * T(column_at_t);
}

// The inputs at row `row` for relaxing the fast states: the (delayed) steering, the friction and,
// in torque mode, the brake torques; in prescribed-speed mode no torque (free rolling).
template <class T>
Input<T> RowInputs(const PreparedTrace& tr, const VehicleParams<T>& p, const T& mu, int row) {
  const FitTrace& f = *tr.trace;
  Input<T> u;
  u.delta_rw_rad = CommandedSteer(tr, p, SteerScale(f, p), f.t_s[row], f.steer[row]);
  for (T& m : u.mu) m = tr.mu_from_column ? T(f.mu[row]) : mu;
  if (tr.torques) {
    for (int i = 0; i < kNumWheels; ++i) u.brake_torque_Nm[i] = T(f.brake_Nm[i][row]);
  }
  return u;
}

// Sets the fast states listed in `relax` (state indices) to the model's steady values at the
// other states and the inputs `u` (three passes): a lagged lateral tire force to its
// steady Dugoff force, a filtered acceleration to the acceleration, a wheel spin to free rolling
// (or its measured speed). They settle within tens of milliseconds (relaxation length / speed,
// the 0.02 s filter, the wheel spin), so a log's first row has them settled.
template <class T>
void RelaxFastStates(const PreparedTrace& tr, const VehicleParams<T>& p, const Input<T>& u, int row,
                     const std::vector<int>& relax, State<T>* x) {
  const FitTrace& f = *tr.trace;
  State<T> d;
  VehicleOutputs<T> out;
  const auto relaxed = [&](int index) {
    return std::find(relax.begin(), relax.end(), index) != relax.end();
  };
  for (int pass = 0; pass < 3; ++pass) {
    Derivative(*x, u, p, &d, &out);
    for (int i = 0; i < kNumWheels; ++i) {
      if (relaxed(kFs + i)) (*x)[kFs + i] = out.wheel[i].lateral_force_ss_N;
      if (relaxed(kOmega + i)) {
        const std::vector<double>& w = f.measured[static_cast<int>(FitChannel::kOmegaFl) + i];
        (*x)[kOmega + i] = !w.empty() && std::isfinite(w[row])
                               ? T(w[row])
                               : out.wheel[i].wheel_speed_mps / p.wheel_radius_m;
      }
    }
    if (relaxed(kAxF)) (*x)[kAxF] = out.ax_mps2;
    if (relaxed(kAyF)) (*x)[kAyF] = out.ay_mps2;
  }
}

// The first row's state of a trace from its unknowns z (PreparedTrace::first_slots), with the
// other fast states (PreparedTrace::first_relaxed) relaxed at the parameters p.
template <class T>
State<T> FirstState(const PreparedTrace& tr, const VehicleParams<T>& p, const T& mu, const T* z) {
  State<T> x = StateFromZ(tr, tr.first_slots, 0, z);
  RelaxFastStates(tr, p, RowInputs(tr, p, mu, 0), 0, tr.first_relaxed, &x);
  return x;
}

// Integrates `x` (the state at row `first`) through rows first..last of the trace: the model's
// Derivative on the trace's inputs, RK4 at the interval's sub-steps. Calls on_row(k, x, outputs)
// at rows first..last-1, and at `last` too if `evaluate_last`. False if the state turns
// non-finite. The same code on double (simulations) and on ceres::Jet (derivatives).
template <class T, class OnRow>
bool IntegrateRows(const PreparedTrace& tr, const VehicleParams<T>& p_in, const T& mu_value,
                   int first, int last, bool evaluate_last, State<T>* x, OnRow&& on_row) {
  const FitTrace& f = *tr.trace;
  const T steer_scale = SteerScale(f, p_in);
  VehicleParams<T> p_scaled;
  if (tr.wheel_inertia_scale != 1.0) {
    p_scaled = p_in;
    p_scaled.wheel_inertia_kgm2 *= T(tr.wheel_inertia_scale);
  }
  const VehicleParams<T>& p = tr.wheel_inertia_scale != 1.0 ? p_scaled : p_in;
  Input<T> u;
  State<T> k1;
  VehicleOutputs<T> out;
  double s0 = 0, s1 = 0, t0 = 0, inv_dt = 0, dvx = 0;
  std::array<double, kNumWheels> b0{}, b1{};
  const auto set_inputs = [&](double t_s) {
    const double frac = (t_s - t0) * inv_dt;
    u.delta_rw_rad = CommandedSteer(tr, p, steer_scale, t_s, s0 + frac * (s1 - s0));
    if (tr.torques) {
      for (int i = 0; i < kNumWheels; ++i) u.brake_torque_Nm[i] = T(b0[i] + frac * (b1[i] - b0[i]));
    }
  };
  const auto finish = [&](State<T>* d) {
    if (!tr.torques) (*d)[kVx] = T(dvx);  // prescribed speed
    (*d)[kX] = T(0.0);
    (*d)[kY] = T(0.0);
    (*d)[kPsi] = T(0.0);
  };
  // Prescribed speed: the drive and brake torques the measured speed implies (fit_inputs.h).
  const auto set_torques = [&](const State<T>& s) {
    if (!tr.torques) {
      PrescribedSpeedTorques(s, tr.steer_lag ? s[kSteerLag] : u.delta_rw_rad, dvx, p, tr.brakes,
                             &u);
    }
  };
  const auto rhs = [&](const T& t, const State<T>& s, State<T>* d) {
    set_inputs(ToDouble(t));
    set_torques(s);
    Derivative(s, u, p, d);
    finish(d);
  };
  for (int k = first; k <= last; ++k) {
    const bool step = k < last;
    if (!step && !evaluate_last) break;
    const T mu = tr.mu_from_column ? T(f.mu[k]) : mu_value;
    for (T& m : u.mu) m = mu;
    t0 = f.t_s[k];
    s0 = f.steer[k];
    s1 = step ? f.steer[k + 1] : s0;
    inv_dt = step ? 1.0 / (f.t_s[k + 1] - t0) : 0.0;
    if (tr.torques) {
      for (int i = 0; i < kNumWheels; ++i) {
        b0[i] = f.brake_Nm[i][k];
        b1[i] = step ? f.brake_Nm[i][k + 1] : b0[i];
      }
    }
    // (At the last row: the last interval's slope, for the implied torques.)
    dvx = tr.torques ? 0.0 : (step ? tr.dvx[k] : (k > 0 ? tr.dvx[k - 1] : 0.0));
    set_inputs(t0);
    set_torques(*x);
    Derivative(*x, u, p, &k1, &out);
    finish(&k1);
    on_row(k, *x, out);
    if (!step) break;
    const int n = tr.substeps[k];
    const double h = (f.t_s[k + 1] - t0) / n;
    for (int j = 0; j < n; ++j) {
      const T tj(t0 + j * h);
      if (j == 0) {
        Rk4StepFromK1(rhs, tj, T(h), k1, x);
      } else {
        Rk4Step(rhs, tj, T(h), x);
      }
      for (int i = 0; i < kNumWheels; ++i) {
        if ((*x)[kOmega + i] < T(0.0)) (*x)[kOmega + i] = T(0.0);  // as the simulator
      }
    }
  }
  for (const T& v : *x) {
    if (!std::isfinite(ToDouble(v))) return false;
  }
  return true;
}

}  // namespace yawlab::fit_internal
