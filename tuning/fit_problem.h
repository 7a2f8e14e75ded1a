// The fit's problem pieces shared by its source files: the free parameters and the model every
// cost function evaluates (FitModel), a trace prepared for one fit (PreparedTrace) and the state
// unknowns of a segment start (StateSlot). tuning/fit_prepare.cc builds them from the options and
// the traces; tuning/fit.cc integrates, builds the Ceres problem and solves it. Internal: nothing
// outside tuning/fit*.cc includes it.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "model/state.h"
#include "model/vehicle_params.h"
#include "tuning/fit.h"

namespace yawlab::fit_internal {

inline constexpr double kContinuityTolerance = 1e-4;  // final solve and covariance (see Solve)

// A state the fit treats as an unknown at a segment start, and its typical magnitude (the unit of
// its parameter coordinate, of its prior and, times kContinuityTolerance, of its continuity).
struct StateSlot {
  int index;
  double scale;
};

// The state unknowns of a segment start. In prescribed-speed mode vx is an input, not an
// unknown; with the steering actuator's lag in play, its state (the lagged road-wheel angle) is
// one.
std::vector<StateSlot> FreeStates(bool torques, bool steer_lag);
// The fast states a trace's first row starts relaxed (not unknowns): the lagged lateral tire
// forces and the filtered accelerations, and in prescribed-speed mode the wheel spins.
std::vector<int> FirstRelaxedStates(bool torques);

// ---------------------------------------------------------------------------------------------
// The free parameters and the model every cost function shares.

struct FreeParameter {
  std::string name;
  std::string unit;
  int field = -1;   // index in VehicleParams::Visit order; -1 = friction
  int field2 = -1;  // a shorthand's second field (the rear axle), tied to `field`; else -1
  double start = 0;
  double scale = 1;             // theta = value / scale
  double lower = 0, upper = 0;  // physical bounds
};

struct FitModel {
  VehicleParamsd base;
  std::vector<FreeParameter> free;
  std::vector<int> field_to_free;  // per Visit field: index in `free` or -1
  int friction_free = -1;          // index in `free` or -1
  double fixed_mu = 1.0;           // where a trace has no mu column and mu is not free
  bool huber = false;
  double huber_a = 1.345;
  double continuity_tolerance = kContinuityTolerance;  // continuity residual unit, in state scales

  // The parameters (and the friction, if free) at theta.
  template <class T>
  VehicleParams<T> Params(const T* theta, T* mu) const {
    VehicleParams<T> p = base.template cast<T>();
    int i = 0;
    p.Visit([&](const char*, T& field, const FieldInfo&) {
      const int j = field_to_free[i++];
      if (j >= 0) field = theta[j] * T(free[j].scale);
    });
    *mu = friction_free >= 0 ? theta[friction_free] * T(free[friction_free].scale) : T(fixed_mu);
    return p;
  }

  // Huber's function per residual, as a residual whose square is the Huber cost.
  template <class T>
  T Robust(const T& e) const {
    if (!huber) return e;
    using std::abs;
    using std::sqrt;
    const T abs_e = abs(e);
    if (abs_e <= T(huber_a)) return e;
    const T value = sqrt(T(2.0 * huber_a) * abs_e - T(huber_a * huber_a));
    return e < T(0.0) ? -value : value;
  }
};

// ---------------------------------------------------------------------------------------------
// A trace prepared for one fit: mode, channels, sigmas, sub-steps, segments.

struct PreparedTrace {
  const FitTrace* trace = nullptr;
  int index = 0;
  bool torques = false;
  bool mu_from_column = false;
  std::vector<int> channels;  // FitChannel values the residuals compare
  std::vector<double> sigma;  // per `channels` entry
  std::vector<bool> sigma_given;
  std::vector<int> valid;              // per `channels` entry: rows with a measurement
  std::vector<int> substeps;           // per row interval
  std::vector<double> dvx;             // per row interval: prescribed vx slope
  std::vector<int> segment_start;      // N + 1 rows; the last is the final row
  std::vector<StateSlot> slots;        // a later segment's start: every state that evolves
  std::vector<StateSlot> first_slots;  // the first segment's start: the slow states only
  std::vector<int> first_relaxed;      // ... the others, relaxed (fit_integrate.h FirstState)
  bool steer_delay = false;            // the steering actuator's delay is free or non-zero
  bool steer_lag = false;              // ... and its lag
  bool brakes = true;                  // prescribed speed: FitOptions::prescribed_brakes
  // Prescribed speed: the wheels' spin inertia is multiplied by this (>= 1) so that the stiff spin
  // dynamics stay stable at the RK4 sub-step (PrepareTrace); the torques the speed implies use the
  // same inertia, so the slip each wheel settles at is unchanged.
  double wheel_inertia_scale = 1.0;
  int rows() const { return static_cast<int>(trace->t_s.size()); }
  int segments() const { return static_cast<int>(segment_start.size()) - 1; }
  int ns() const { return static_cast<int>(slots.size()); }
  int ns_first() const { return static_cast<int>(first_slots.size()); }
  // Residual rows of segment s: [first, end) (the last segment includes the final row).
  int SegmentEnd(int s) const { return s + 1 == segments() ? rows() : segment_start[s + 1]; }
  int MeasurementResiduals(int s) const {
    return (SegmentEnd(s) - segment_start[s]) * static_cast<int>(channels.size());
  }
};

// A free parameter by its --free name, started from `start` (friction from start_mu).
FreeParameter MakeFreeParameter(const std::string& name, const VehicleParamsd& start,
                                double start_mu);
// A trace prepared for one fit; throws InputError for a speed mode the trace cannot serve.
PreparedTrace PrepareTrace(const FitTrace& f, int index, const FitOptions& options,
                           bool friction_free, const VehicleParamsd& start);
// RMS, NRMSE and R^2 of simulated against measured (NaN when the simulation diverged).
FitQuality Quality(const std::vector<double>& measured, const std::vector<double>& simulated);

}  // namespace yawlab::fit_internal
