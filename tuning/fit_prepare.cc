// Preparing a fit: the free parameters, each trace's mode, channels, noise sigmas, sub-steps and
// segments, the --free names; and the quality figures of a simulation.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "model/io/csv.h"
#include "tuning/fit_internal.h"
#include "tuning/fit_problem.h"

namespace yawlab {
namespace fit_internal {
namespace {

// FitOptions::segments = 0: one segment per started 8 s. Segments cost Jacobian work (each adds
// an initial state, and the continuation a second solve): the 8 s acceptance fit takes 6 Jacobians
// single-shot and 9 with two segments, which the second core only wins back when it is idle.
constexpr double kAutoSegment_s = 8.0;
constexpr int kMinSegmentRows = 10;
constexpr double kNoiseFloorOfRange = 1e-4;  // estimated sigma >= this * channel range

}  // namespace

std::vector<StateSlot> FreeStates(bool torques, bool steer_lag) {
  std::vector<StateSlot> slots;
  if (torques) slots.push_back({kVx, 10.0});
  slots.push_back({kVy, 0.1});
  slots.push_back({kR, 0.1});
  slots.push_back({kPhi, 0.01});
  slots.push_back({kP, 0.1});
  for (int i = 0; i < kNumWheels; ++i) slots.push_back({kOmega + i, 10.0});
  for (int i = 0; i < kNumWheels; ++i) slots.push_back({kFs + i, 1000.0});
  slots.push_back({kAxF, 1.0});
  slots.push_back({kAyF, 1.0});
  if (steer_lag) slots.push_back({kSteerLag, 0.01});
  return slots;
}

std::vector<int> FirstRelaxedStates(bool torques) {
  std::vector<int> relaxed;
  if (!torques) {
    for (int i = 0; i < kNumWheels; ++i) relaxed.push_back(kOmega + i);
  }
  for (int i = 0; i < kNumWheels; ++i) relaxed.push_back(kFs + i);
  relaxed.push_back(kAxF);
  relaxed.push_back(kAyF);
  return relaxed;
}

FreeParameter MakeFreeParameter(const std::string& name, const VehicleParamsd& start,
                                double start_mu) {
  FreeParameter fp;
  fp.name = name;
  if (name == kFrictionName) {
    fp.unit = "1";
    fp.start = start_mu;
    fp.lower = kFrictionMin;
    fp.upper = kFrictionMax;
  } else {
    // A shorthand (kFieldShorthands) frees both axles' fields as one parameter.
    std::string field_name = name, second;
    for (const FieldShorthand& s : kFieldShorthands) {
      if (name == s.name) {
        field_name = s.front;
        second = s.rear;
      }
    }
    int i = 0;
    double second_value = 0;
    start.Visit([&](const char* field, const double& value, const FieldInfo& info) {
      if (second == field) {
        fp.field2 = i;
        second_value = value;
      }
      if (field_name == field) {
        fp.field = i;
        fp.unit = info.unit;
        fp.start = value;
        fp.lower = info.min;
        fp.upper = info.max;
      }
      ++i;
    });
    if (fp.field2 >= 0 && second_value != fp.start) {
      throw InputError("--free " + name + ": ties " + field_name + " and " + second +
                       ", but the start vehicle has " + Format(fp.start) + " and " +
                       Format(second_value) + "; free " + field_name + " and " + second +
                       " separately");
    }
  }
  fp.scale = std::abs(fp.start) > 0 ? std::abs(fp.start) : 0.01 * (fp.upper - fp.lower);
  return fp;
}

PreparedTrace PrepareTrace(const FitTrace& f, int index, const FitOptions& options,
                           bool friction_free, const VehicleParamsd& start) {
  PreparedTrace tr;
  tr.trace = &f;
  tr.index = index;
  const bool has_speed = !f.vx_mps.empty();
  switch (options.speed_mode) {
    case SpeedMode::kAuto:
      tr.torques = f.HasBrakes();
      break;
    case SpeedMode::kPrescribed:
      if (!has_speed) {
        throw InputError(f.file + ": prescribed-speed mode needs a 'vx_mps' column");
      }
      tr.torques = false;
      break;
    case SpeedMode::kTorques:
      if (!f.HasBrakes()) {
        throw InputError(f.file + ": torque mode needs the columns " + kBrakeColumns[0] + ", " +
                         kBrakeColumns[1] + ", " + kBrakeColumns[2] + ", " + kBrakeColumns[3]);
      }
      tr.torques = true;
      break;
  }
  if (tr.torques && (!has_speed || !std::isfinite(f.vx_mps[0]))) {
    throw InputError(f.file + ":" + std::to_string(CsvTable::LineOfRow(0)) +
                     ": torque mode needs the initial speed: a 'vx_mps' column with a value in "
                     "the first row");
  }
  if (!tr.torques) {
    if (!has_speed) {
      throw InputError(f.file + ": no speed input: the fit needs 'vx_mps' (prescribed speed) or " +
                       "the four brake_*_Nm columns (torques as inputs)");
    }
    for (size_t k = 0; k < f.vx_mps.size(); ++k) {
      if (!std::isfinite(f.vx_mps[k])) {
        throw InputError(f.file + ":" + std::to_string(CsvTable::LineOfRow(k)) +
                         ": column 'vx_mps': empty cell; prescribed-speed mode needs the speed " +
                         "at every row");
      }
      if (f.vx_mps[k] < 1.0) {
        throw InputError(f.file + ":" + std::to_string(CsvTable::LineOfRow(k)) +
                         ": column 'vx_mps': " + Format(f.vx_mps[k]) +
                         " m/s; the fit needs a moving car (vx >= 1 m/s)");
      }
    }
  }
  tr.mu_from_column = !f.mu.empty() && !friction_free;
  for (int c = 0; c < kNumFitChannels; ++c) {
    const FitChannel ch = ChannelAt(c);
    if (!f.Has(ch)) continue;
    if (!tr.torques && (ch == FitChannel::kVx || ch == FitChannel::kAx)) continue;
    const std::vector<double>& y = f.measured[c];
    int valid = 0;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double v : y) {
      if (!std::isfinite(v)) continue;
      ++valid;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (valid == 0) continue;
    double sigma = 0;
    bool given = false;
    const auto it = options.noise.find(kChannels[c].column);
    if (it != options.noise.end()) {
      sigma = it->second;
      given = true;
    } else {
      sigma = std::max(EstimateNoiseSigma(y), kNoiseFloorOfRange * (hi - lo));
      if (!(sigma > 0)) sigma = 1e-6;
    }
    tr.channels.push_back(c);
    tr.sigma.push_back(sigma);
    tr.sigma_given.push_back(given);
    tr.valid.push_back(valid);
  }
  if (tr.channels.empty()) {
    throw InputError(f.file + ": no measured channel to fit (columns the fit compares: " +
                     JoinNames(ChannelColumns()) + "; vx_mps and ax_mps2 in torque mode only)");
  }
  const int rows = tr.rows();
  tr.substeps.resize(rows - 1);
  tr.dvx.assign(rows - 1, 0.0);
  for (int k = 0; k + 1 < rows; ++k) {
    const double dt = f.t_s[k + 1] - f.t_s[k];
    tr.substeps[k] = std::max(1, static_cast<int>(std::ceil(dt / options.max_step_s - 1e-9)));
    if (!tr.torques) tr.dvx[k] = (f.vx_mps[k + 1] - f.vx_mps[k]) / dt;
  }
  int n = options.segments > 0
              ? options.segments
              : static_cast<int>(std::ceil(f.duration_s() / kAutoSegment_s - 1e-9));
  n = std::max(1, std::min(n, (rows - 1) / kMinSegmentRows));
  for (int s = 0; s <= n; ++s) {
    tr.segment_start.push_back(
        static_cast<int>(std::lround(static_cast<double>(s) * (rows - 1) / n)));
  }
  const auto active = [&](const char* name, double start_value) {
    return start_value > 0 ||
           std::find(options.free.begin(), options.free.end(), name) != options.free.end();
  };
  tr.steer_delay = active("steering_delay_s", start.steering_delay_s);
  tr.steer_lag = active("steering_lag_time_constant_s", start.steering_lag_time_constant_s);
  tr.slots = FreeStates(tr.torques, tr.steer_lag);
  tr.first_relaxed = FirstRelaxedStates(tr.torques);
  for (const StateSlot& slot : tr.slots) {
    if (std::find(tr.first_relaxed.begin(), tr.first_relaxed.end(), slot.index) ==
        tr.first_relaxed.end()) {
      tr.first_slots.push_back(slot);
    }
  }
  tr.brakes = options.prescribed_brakes;
  if (!tr.torques) {
    // The wheel spin's eigenvalue C_lambda*R_w^2/(I_w*v) at the slowest row: at most 1/h
    // (RK4 is stable to 2.8/h), by slowing the spin if need be. At the default 1 ms sub-step the
    // paper car needs no slowing above 2.2 m/s.
    double v_min = std::numeric_limits<double>::infinity();
    for (double v : f.vx_mps) v_min = std::min(v_min, v);
    const double c_lambda =
        std::max(start.front_longitudinal_stiffness_N, start.rear_longitudinal_stiffness_N);
    double h = 0;
    for (int k = 0; k + 1 < rows; ++k) h = std::max(h, (f.t_s[k + 1] - f.t_s[k]) / tr.substeps[k]);
    const double eigen =
        c_lambda * start.wheel_radius_m * start.wheel_radius_m / (start.wheel_inertia_kgm2 * v_min);
    tr.wheel_inertia_scale = std::max(1.0, h * eigen);
  }
  return tr;
}

FitQuality Quality(const std::vector<double>& measured, const std::vector<double>& simulated) {
  FitQuality q;
  double sse = 0, sum = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
  int n = 0;
  bool diverged = false;
  for (size_t k = 0; k < measured.size(); ++k) {
    if (!std::isfinite(measured[k])) continue;
    if (!std::isfinite(simulated[k])) diverged = true;
    const double e = simulated[k] - measured[k];
    sse += e * e;
    sum += measured[k];
    lo = std::min(lo, measured[k]);
    hi = std::max(hi, measured[k]);
    ++n;
  }
  if (n == 0 || diverged) return {kNaN, kNaN, kNaN};
  const double mean = sum / n;
  double sst = 0;
  for (double y : measured) {
    if (std::isfinite(y)) sst += (y - mean) * (y - mean);
  }
  q.rms = std::sqrt(sse / n);
  q.nrmse = hi > lo ? q.rms / (hi - lo) : kNaN;
  q.r2 = sst > 0 ? 1.0 - sse / sst : kNaN;
  return q;
}

}  // namespace fit_internal

using namespace fit_internal;  // NOLINT: the fit's shared helpers

// ---------------------------------------------------------------------------------------------
// Public helpers.

std::vector<std::string> FreeableNames() {
  std::vector<std::string> names;
  const VehicleParamsd p;
  p.Visit([&](const char* name, const double&, const FieldInfo&) { names.push_back(name); });
  for (const FieldShorthand& s : kFieldShorthands) names.push_back(s.name);
  names.push_back(kFrictionName);
  return names;
}

void CheckFreeNames(const std::vector<std::string>& names) {
  const std::vector<std::string> valid = FreeableNames();
  std::set<std::string> seen;
  for (const std::string& name : names) {
    if (std::find(valid.begin(), valid.end(), name) == valid.end()) {
      throw InputError("--free: unknown parameter '" + name + "'" + Suggest(name, valid) +
                       "; free any of: " + JoinNames(valid));
    }
    if (!seen.insert(name).second) {
      throw InputError("--free: parameter '" + name + "' is given twice");
    }
  }
  for (const FieldShorthand& s : kFieldShorthands) {
    for (const char* axle : {s.front, s.rear}) {
      if (seen.count(s.name) > 0 && seen.count(axle) > 0) {
        throw InputError(std::string("--free: '") + s.name + "' ties both axles and '" + axle +
                         "' frees one of them: give either the one name or the axle names");
      }
    }
  }
}

}  // namespace yawlab
