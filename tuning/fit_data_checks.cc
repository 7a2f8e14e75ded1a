#include "tuning/fit_data_checks.h"

#include <cmath>

#include "model/io/errors.h"
#include "model/units.h"
#include "tuning/fit_internal.h"

namespace yawlab {

using namespace fit_internal;  // NOLINT: the fit's shared helpers

namespace {

constexpr int kMinRows = 20;
constexpr double kSlopeHalfWindow_s = 0.1;
constexpr double kMinKinematicAy_mps2 = 0.5;
constexpr double kSmoothHalfWindow_s = 0.25;
constexpr double kLowAyShareOfG = 0.5;
constexpr double kMinKinematicYawRate_radps = 0.02;
// Without a vy column the dvy/dt term is missing: a wider band (still far from 3.6, 9.81, 57.3).
constexpr double kAyRatioMin = 0.8, kAyRatioMax = 1.25;
constexpr double kAyRatioMinNoVy = 0.6, kAyRatioMaxNoVy = 1.35;
constexpr double kYawGainMin = 0.1, kYawGainMax = 3.0;
constexpr double kG = 9.80665;

// Central-difference slope over +-kSlopeHalfWindow_s (NaN where the window leaves the trace).
std::vector<double> Slope(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<double> d(y.size(), kNaN);
  const int n = static_cast<int>(y.size());
  int lo = 0, hi = 0;
  for (int k = 0; k < n; ++k) {
    while (lo < k && t[k] - t[lo + 1] >= kSlopeHalfWindow_s) ++lo;
    while (hi + 1 < n && t[hi] - t[k] < kSlopeHalfWindow_s) ++hi;
    if (lo < k && hi > k && t[hi] > t[lo]) d[k] = (y[hi] - y[lo]) / (t[hi] - t[lo]);
  }
  return d;
}

// Centred moving average over +-kSmoothHalfWindow_s (NaN where the window is incomplete or holds
// a NaN): the same linear filter on both sides of a ratio keeps the ratio and removes the
// transients (tire lag, yaw inertia) that a quick steer shows.
std::vector<double> Smooth(const std::vector<double>& t, const std::vector<double>& y) {
  const int n = static_cast<int>(y.size());
  std::vector<double> out(n, kNaN);
  for (int k = 0; k < n; ++k) {
    if (t[k] - t.front() < kSmoothHalfWindow_s || t.back() - t[k] < kSmoothHalfWindow_s) continue;
    double sum = 0;
    int count = 0;
    for (int j = k; j >= 0 && t[k] - t[j] <= kSmoothHalfWindow_s; --j, ++count) sum += y[j];
    for (int j = k + 1; j < n && t[j] - t[k] <= kSmoothHalfWindow_s; ++j, ++count) sum += y[j];
    out[k] = sum / count;  // NaN propagates
  }
  return out;
}

// The least-squares ratio of y to x over the rows where both are finite and keep(row); *rows:
// how many. NaN without rows.
template <class Keep>
double RatioOver(const std::vector<double>& y, const std::vector<double>& x, Keep keep, int* rows) {
  double num = 0, den = 0;
  *rows = 0;
  for (size_t k = 0; k < y.size(); ++k) {
    if (!std::isfinite(x[k]) || !std::isfinite(y[k]) || !keep(k)) continue;
    num += y[k] * x[k];
    den += x[k] * x[k];
    ++*rows;
  }
  return *rows > 0 ? num / den : kNaN;
}

// One candidate explanation: measured = true * factor for each column.
struct Hypothesis {
  double speed = 1;  // vx_mps as measured / true
  double yaw = 1;    // yaw_rate_radps
  double ay = 1;     // ay_mps2
  double steer = 1;  // steering
  int cost = 0;
  std::vector<std::string> parts;
};

}  // namespace

DataCheckResult CheckTraceKinematics(const FitTrace& f, const VehicleParamsd& p) {
  DataCheckResult out;
  const std::vector<double>& r = f.measured[static_cast<int>(FitChannel::kYawRate)];
  const std::vector<double>& ay = f.measured[static_cast<int>(FitChannel::kAy)];
  const std::vector<double>& beta = f.measured[static_cast<int>(FitChannel::kBeta)];
  const std::vector<double>& vx = f.vx_mps;
  if (r.empty() || vx.empty()) return out;
  const size_t n = f.t_s.size();
  const double l = p.wheelbase_m();
  const double steer_scale = f.steer_is_road_wheel ? 1.0 : kPi / 180.0 / p.steering_ratio;

  if (!ay.empty()) {
    std::vector<double> vy(n, 0.0);
    for (size_t k = 0; k < n; ++k) {
      if (!f.vy_mps.empty()) {
        vy[k] = f.vy_mps[k];
      } else if (!beta.empty()) {
        vy[k] = vx[k] * std::tan(beta[k]);
      }
    }
    const std::vector<double> dvy = Slope(f.t_s, vy);
    std::vector<double> kinematic(n);
    for (size_t k = 0; k < n; ++k) kinematic[k] = vx[k] * r[k] + dvy[k];
    const std::vector<double> kin_s = Smooth(f.t_s, kinematic);
    out.ay_ratio = RatioOver(
        Smooth(f.t_s, ay), kin_s,
        [&](size_t k) { return std::abs(kin_s[k]) >= kMinKinematicAy_mps2; }, &out.ay_rows);
    out.ay_checked = out.ay_rows >= kMinRows;
  }
  {
    std::vector<double> kinematic(n), lateral(n);
    for (size_t k = 0; k < n; ++k) {
      kinematic[k] = vx[k] * f.steer[k] * steer_scale / l;
      lateral[k] = vx[k] * kinematic[k];  // the kinematic ay: independent of the yaw rate's unit
    }
    const std::vector<double> kin_s = Smooth(f.t_s, kinematic);
    const std::vector<double> lateral_s = Smooth(f.t_s, lateral);
    out.yaw_gain = RatioOver(
        Smooth(f.t_s, r), kin_s,
        [&](size_t k) {
          return std::abs(kin_s[k]) >= kMinKinematicYawRate_radps &&
                 std::abs(lateral_s[k]) <= kLowAyShareOfG * kG;
        },
        &out.yaw_rows);
    out.yaw_checked = out.yaw_rows >= kMinRows;
  }
  // Does a hypothesis bring every ratio that was checked into range?
  const bool has_vy = !f.vy_mps.empty() || !beta.empty();
  const double ay_min = has_vy ? kAyRatioMin : kAyRatioMinNoVy;
  const double ay_max = has_vy ? kAyRatioMax : kAyRatioMaxNoVy;
  const auto passes = [&](const Hypothesis& h) {
    if (out.ay_checked) {
      const double corrected = out.ay_ratio * h.speed * h.yaw / h.ay;
      if (!(corrected >= ay_min && corrected <= ay_max)) return false;
    }
    if (out.yaw_checked) {
      const double corrected = out.yaw_gain * h.speed * h.steer / h.yaw;
      if (!(corrected >= kYawGainMin && corrected <= kYawGainMax)) return false;
    }
    return true;
  };
  if (passes(Hypothesis{})) return out;

  struct Option {
    double factor;
    const char* what;
    int cost;
  };
  const Option speeds[] = {
      {1, "", 0},
      {3.6, "vx_mps looks like km/h (factor 3.6): map it as NAME[km/h]=vx_mps", 1},
      {2.23694, "vx_mps looks like mph (factor 2.237): map it as NAME[mph]=vx_mps", 1}};
  const Option yaws[] = {
      {1, "", 0},
      {180.0 / kPi,
       "yaw_rate_radps looks like deg/s (factor 57.3): map it as NAME[deg/s]=yaw_rate_radps", 1}};
  const Option ays[] = {
      {1, "", 0},
      {1.0 / kG, "ay_mps2 looks like g (factor 9.81): map it as NAME[g]=ay_mps2", 1},
      {-1.0,
       "ay_mps2 has the other sign than the yaw rate and the speed give (its y axis to the left?): "
       "map it as -NAME=ay_mps2",
       1},
      {-1.0 / kG,
       "ay_mps2 looks like g (factor 9.81) of the other sign: map it as -NAME[g]=ay_mps2", 2}};
  std::vector<Hypothesis> best;
  for (const Option& s : speeds) {
    for (const Option& y : yaws) {
      for (const Option& a : ays) {
        for (int signs = 0; signs < 4; ++signs) {  // bit 0: steering flipped; bit 1: r and ay
          Hypothesis h;
          h.speed = s.factor;
          h.yaw = y.factor * ((signs & 2) ? -1.0 : 1.0);
          h.ay = a.factor * ((signs & 2) ? -1.0 : 1.0);
          h.steer = (signs & 1) ? -1.0 : 1.0;
          for (const Option* o : {&s, &y, &a}) {
            if (o->cost > 0) {
              h.parts.push_back(o->what);
              h.cost += o->cost;
            }
          }
          if (signs == 1 || signs == 2) {
            h.parts.push_back(
                "sign convention: the yaw rate (and ay) turn against the steering; yawlab uses SAE "
                "(positive steer, yaw rate and ay to the right), ISO 8855 has them to the left: "
                "flip the steering (-NAME=" +
                std::string(f.steer_is_road_wheel ? "delta_rw_rad" : "steer_sw_deg") +
                ") or the yaw rate and ay (-NAME=yaw_rate_radps, -NAME=ay_mps2), whichever is "
                "not SAE");
            ++h.cost;
          }
          if (signs == 3) continue;  // both flipped: the same as neither
          if (!passes(h)) continue;
          if (best.empty() || h.cost < best.front().cost) best.clear();
          if (best.empty() || h.cost == best.front().cost) best.push_back(h);
        }
      }
    }
  }
  std::string evidence;
  if (out.ay_checked) {
    evidence = "ay / (vx*r + dvy/dt) = " + Format(out.ay_ratio, 3) + " over " +
               std::to_string(out.ay_rows) + " rows (expected " + Format(ay_min, 2) + " to " +
               Format(ay_max, 3) + ")";
  }
  if (out.yaw_checked) {
    evidence += (evidence.empty() ? "" : "; ") +
                std::string("yaw rate / (vx*delta/l) at low ay = ") + Format(out.yaw_gain, 3) +
                " over " + std::to_string(out.yaw_rows) + " rows (expected " +
                Format(kYawGainMin, 2) + " to " + Format(kYawGainMax, 2) + ")";
  }
  if (best.empty()) {
    out.message =
        "the kinematics do not add up and no unit or sign mistake explains it: " + evidence +
        "; check the columns' meaning and units (SI units, SAE signs)";
    out.problems.push_back("inconsistent kinematics");
    return out;
  }
  // The parts every best hypothesis shares are the verdict; alternatives are listed after.
  out.problems = best.front().parts;
  out.message = JoinNames(best.front().parts);
  for (size_t i = 1; i < best.size(); ++i) {
    const std::string alternative = "; or: " + JoinNames(best[i].parts);
    if (best[i].parts != best.front().parts && out.message.find(alternative) == std::string::npos) {
      out.message += alternative;
    }
  }
  out.message += " (evidence: " + evidence + ")";
  return out;
}

void RequireConsistentTrace(const FitTrace& trace, const VehicleParamsd& vehicle) {
  const DataCheckResult r = CheckTraceKinematics(trace, vehicle);
  if (!r.message.empty()) {
    throw InputError(trace.file + ": data check failed: " + r.message +
                     "; --no-data-checks skips this check");
  }
}

}  // namespace yawlab
