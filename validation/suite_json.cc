#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "model/io/csv.h"
#include "validation/suite.h"

namespace yawlab {
namespace {

// A figure as the CSV tables print it (9 significant digits, so 19.9 and not
// 19.900000000000002), null when it does not exist.
nlohmann::ordered_json NumberOrNull(double v) {
  if (!std::isfinite(v)) return nullptr;
  return std::stod(FormatCsvNumber(v));
}

}  // namespace

std::string SuiteSummaryJson(const SuiteResult& result, const SuiteOptions& options) {
  using Json = nlohmann::ordered_json;
  const size_t n_mu = options.lane_change_mu.size();
  Json controllers = Json::array();
  for (const SuiteControllerResult& c : result.controllers) {
    Json j;
    j["controller"] = c.label;
    const Fmvss126Result& f = c.fmvss126;
    Json fmvss;
    fmvss["a_deg"] = NumberOrNull(f.a_deg);
    fmvss["runs"] = static_cast<int>(f.runs.size());
    fmvss["passed"] = f.passed();
    const Fmvss126Failure failure = f.first_failure();
    fmvss["compliant"] = !failure.any;
    if (failure.any) {
      Json first;
      first["direction"] =
          failure.direction == 0 ? Json(nullptr) : Json(failure.direction < 0 ? "left" : "right");
      first["multiple"] = NumberOrNull(failure.multiple);
      first["amplitude_deg"] = NumberOrNull(failure.amplitude_deg);
      first["reason"] = failure.reason;
      fmvss["first_failure"] = first;
    } else {
      fmvss["first_failure"] = nullptr;
    }
    j["fmvss126"] = fmvss;
    for (size_t part = 0; part < 2; ++part) {
      Json list = Json::array();
      for (size_t mi = 0; mi < n_mu; ++mi) {
        const SpeedSearch& s = c.lane_change[part * n_mu + mi];
        Json e;
        e["mu"] = NumberOrNull(s.mu);
        e["highest_passed_kmh"] = NumberOrNull(s.highest_passed_kmh);
        e["passed_at_max"] = s.passed_at_max;
        list.push_back(e);
      }
      j[part == 0 ? "iso3888_1" : "iso3888_2"] = list;
    }
    const Iso7401Result& step = c.iso7401;
    Json iso7401;
    iso7401["amplitude_sw_deg"] = NumberOrNull(step.amplitude_deg);
    iso7401["yaw_rate_gain_per_s"] = NumberOrNull(step.yaw_rate.gain);
    iso7401["yaw_rate_response_time_s"] = NumberOrNull(step.yaw_rate.response_time_s);
    iso7401["yaw_rate_overshoot_pct"] = NumberOrNull(100.0 * step.yaw_rate.overshoot);
    j["iso7401"] = iso7401;
    Json iso4138;
    iso4138["understeer_gradient_left_deg_per_g"] =
        NumberOrNull(c.iso4138[0].understeer_gradient_deg_per_g);
    iso4138["understeer_gradient_right_deg_per_g"] =
        NumberOrNull(c.iso4138[1].understeer_gradient_deg_per_g);
    j["iso4138"] = iso4138;
    Json paper = Json::array();
    for (const ComparisonRun& r : result.paper.runs) {
      if (r.controller != c.label) continue;
      Json e;
      e["scenario"] = r.scenario;
      e["status"] = RunStatusName(r.status);
      e["peak_abs_beta_rad"] = NumberOrNull(r.metrics.peak_abs_beta_rad);
      e["yaw_rate_rms_error_radps"] = NumberOrNull(r.metrics.yaw_rate_rms_error_radps);
      e["spun"] = r.metrics.spun;
      paper.push_back(e);
    }
    j["paper"] = paper;
    controllers.push_back(j);
  }
  Json root;
  root["format"] = "yawlab suite summary 1";
  root["controllers"] = controllers;
  return root.dump(2) + "\n";
}

}  // namespace yawlab
