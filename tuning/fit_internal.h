// Internal helpers shared by the fit's source files (tuning/fit.cc: integrating, the Ceres problem
// and its solve; fit_prepare.cc: free parameters and prepared traces, with fit_problem.h;
// fit_trace.cc: reading traces and --map; fit_report.cc: the reports; fit_synthetic.cc;
// fit_quality.cc: the gate; fit_data_checks.cc). Not installed API: nothing outside
// tuning/fit*.cc includes it.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "model/state.h"
#include "tuning/fit.h"

namespace yawlab::fit_internal {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct ChannelSpec {
  const char* column;
  const char* unit;
};
inline constexpr ChannelSpec kChannels[kNumFitChannels] = {
    {"yaw_rate_radps", "rad/s"}, {"ay_mps2", "m/s^2"},        {"beta_rad", "rad"},
    {"roll_rad", "rad"},         {"omega_fl_radps", "rad/s"}, {"omega_fr_radps", "rad/s"},
    {"omega_rl_radps", "rad/s"}, {"omega_rr_radps", "rad/s"}, {"vx_mps", "m/s"},
    {"ax_mps2", "m/s^2"}};
inline constexpr const char* kBrakeColumns[kNumWheels] = {"brake_fl_Nm", "brake_fr_Nm",
                                                          "brake_rl_Nm", "brake_rr_Nm"};

inline FitChannel ChannelAt(int i) { return static_cast<FitChannel>(i); }

// `value` with `digits` significant digits ("n/a" when not finite).
std::string Format(double value, int digits = 6);
// The channel columns in FitChannel order.
std::vector<std::string> ChannelColumns();
// "a, b, c".
std::string JoinNames(const std::vector<std::string>& names);
// " (did you mean 'X'?)" for the nearest candidate, or "".
std::string Suggest(const std::string& name, const std::vector<std::string>& candidates);
// "dir/name.csv" -> "name".
std::string FileStem(const std::string& path);

}  // namespace yawlab::fit_internal
