#include "tuning/design_spec.h"

#include <algorithm>

#include "control/io/controller_io.h"
#include "model/io/errors.h"
#include "model/io/json_reader.h"
#include "sim/io/scenario_io.h"

namespace yawlab {
namespace {

std::string Resolve(const std::string& spec_file, const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  const size_t slash = spec_file.find_last_of('/');
  return slash == std::string::npos ? path : spec_file.substr(0, slash + 1) + path;
}

std::string Suggest(const std::string& name, const std::vector<std::string>& candidates) {
  const std::string near = NearestName(name, candidates);
  return near.empty() ? std::string() : " (did you mean '" + near + "'?)";
}

// The variables: each a numeric key of the start controller, with bounds in order.
void ReadVariables(JsonObjectReader& r, ControllerSpec* start_controller, DesignSpec* spec_out) {
  DesignSpec& spec = *spec_out;
  const ControllerSpec& start = *start_controller;
  std::vector<std::string> fields;
  for (const SpecField& f : NumericFields(start_controller)) fields.push_back(f.path);
  std::vector<JsonObjectReader> vars = r.ObjectArray("variables", 1);
  for (JsonObjectReader& v : vars) {
    TuneVariable t;
    t.path = v.String("path");
    if (std::find(fields.begin(), fields.end(), t.path) == fields.end()) {
      v.Fail("path", "'" + t.path + "' is not a numeric key of a '" + start.type + "' controller" +
                         Suggest(t.path, fields));
    }
    t.lo = v.Number("min", -1e9, 1e9);
    t.hi = v.Number("max", -1e9, 1e9);
    t.log_scale = v.BoolOr("log_scale", false);
    if (!(t.lo < t.hi)) {
      v.Fail("max", "the bounds are inverted or empty (min " + FormatNumberForMessage(t.lo) +
                        " must be below max " + FormatNumberForMessage(t.hi) + ")");
    }
    if (t.log_scale && t.lo <= 0.0) {
      v.Fail("min", "a log-scaled variable needs min > 0, got " + FormatNumberForMessage(t.lo));
    }
    for (const TuneVariable& other : spec.variables) {
      if (other.path == t.path) v.Fail("path", "'" + t.path + "' is listed twice");
    }
    v.Finish();
    spec.variables.push_back(t);
  }
}

// evaluation.standard_tests; returns the base scenario file of the standard tests.
std::string ReadStandardTests(JsonObjectReader& ev, const std::string& path,
                              const std::string& data_dir, DesignSpec* spec_out) {
  DesignSpec& spec = *spec_out;
  std::string base_file = data_dir + "/scenarios/standard/base_80kmh_mu1.json";
  if (!ev.Has("standard_tests")) return base_file;
  JsonObjectReader st = ev.Object("standard_tests");
  const std::vector<std::string> known = {"base_scenario",  "fmvss126", "iso3888",
                                          "iso3888_driver", "iso7401",  "iso4138"};
  for (const std::string& key : st.Keys()) {
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      st.Fail(key, "unknown standard test '" + key +
                       "' (known: fmvss126, iso3888, iso7401, iso4138; and base_scenario, "
                       "iso3888_driver)" +
                       Suggest(key, known));
    }
  }
  if (st.Has("base_scenario")) base_file = Resolve(path, st.String("base_scenario"));
  if (st.Has("fmvss126")) {
    JsonObjectReader f = st.Object("fmvss126");
    spec.fmvss126_max_amplitude_deg =
        f.NumberOr("max_amplitude_deg", spec.fmvss126_max_amplitude_deg, 1.0, 300.0, "deg");
    f.Finish();
    spec.fmvss126 = true;
  }
  if (st.Has("iso3888")) {
    for (JsonObjectReader& c : st.ObjectArray("iso3888", 1)) {
      Iso3888Case k;
      k.part = c.Integer("part", 1, 2);
      k.mu = c.Number("mu", 0.05, 1.5);
      c.Finish();
      spec.iso3888.push_back(k);
    }
  }
  if (st.Has("iso3888_driver")) {
    const std::string driver = st.String("iso3888_driver", {"preview", "lq_preview"});
    ParseLaneChangeDriver(driver, &spec.iso3888_driver);
  }
  if (st.Has("iso7401")) {
    st.Object("iso7401").Finish();
    spec.iso7401 = true;
  }
  if (st.Has("iso4138")) {
    st.Object("iso4138").Finish();
    spec.iso4138 = true;
  }
  st.Finish();
  return base_file;
}

// evaluation: the scenarios, the uncertainty set and the standard tests.
void ReadEvaluation(JsonObjectReader& r, const std::string& path, const std::string& data_dir,
                    DesignSpec* spec_out) {
  DesignSpec& spec = *spec_out;
  JsonObjectReader ev = r.Object("evaluation");
  if (ev.Has("scenarios")) {
    const nlohmann::json& list = ev.Get("scenarios");
    if (!list.is_array()) ev.Fail("scenarios", "expected an array of scenario files");
    for (size_t i = 0; i < list.size(); ++i) {
      if (!list[i].is_string()) {
        ev.Fail("scenarios[" + std::to_string(i) + "]", "expected a scenario file name");
      }
      spec.scenarios.push_back(LoadScenario(Resolve(path, list[i].get<std::string>())));
    }
  }
  for (size_t i = 0; i < spec.scenarios.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (spec.scenarios[i].name == spec.scenarios[j].name) {
        ev.Fail("scenarios[" + std::to_string(i) + "]",
                "two scenarios are named '" + spec.scenarios[i].name + "'");
      }
    }
  }
  spec.uncertainty = ev.Has("uncertainty")
                         ? LoadUncertaintySet(Resolve(path, ev.String("uncertainty")))
                         : NominalOnly();
  const std::string base_file = ReadStandardTests(ev, path, data_dir, &spec);
  ev.Finish();
  spec.base = LoadScenario(base_file);
  if (spec.scenarios.empty() && !spec.fmvss126 && spec.iso3888.empty() && !spec.iso7401 &&
      !spec.iso4138) {
    r.Fail("evaluation", "nothing to evaluate: no scenarios and no standard tests");
  }
}

void ReadCostWeights(JsonObjectReader& r, CostWeights* weights) {
  if (r.Has("cost_weights")) {
    JsonObjectReader w = r.Object("cost_weights");
    CostWeights& cw = *weights;
    cw.yaw_rate_rms = w.NumberOr("yaw_rate_rms", cw.yaw_rate_rms, 0.0, 1e6);
    cw.sideslip_violation = w.NumberOr("sideslip_violation", cw.sideslip_violation, 0.0, 1e6);
    cw.brake_effort = w.NumberOr("brake_effort", cw.brake_effort, 0.0, 1e6);
    cw.afs_effort = w.NumberOr("afs_effort", cw.afs_effort, 0.0, 1e6);
    cw.chattering = w.NumberOr("chattering", cw.chattering, 0.0, 1e6);
    cw.speed_loss = w.NumberOr("speed_loss", cw.speed_loss, 0.0, 1e6);
    w.Finish();
  }
}

// requirements: each checked against what the evaluation set holds.
void ReadRequirements(JsonObjectReader& r, DesignSpec* spec_out) {
  DesignSpec& spec = *spec_out;
  std::vector<std::string> names;
  for (const Scenario& s : spec.scenarios) names.push_back(s.name);
  const auto check_name = [&](const JsonObjectReader& reader, const std::string& key,
                              const std::string& name) {
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      reader.Fail(key, "scenario '" + name + "' is not in the evaluation set (" +
                           (list.empty() ? std::string("none") : list) + ")" +
                           Suggest(name, names));
    }
  };
  if (r.Has("requirements")) {
    JsonObjectReader q = r.Object("requirements");
    DesignRequirements& req = spec.requirements;
    if (q.Has("fmvss126_compliant")) {
      req.fmvss126_compliant = q.Bool("fmvss126_compliant");
      if (req.fmvss126_compliant && !spec.fmvss126) {
        q.Fail("fmvss126_compliant", "needs evaluation.standard_tests.fmvss126");
      }
    }
    if (q.Has("iso3888_margin_kmh")) {
      req.has_iso3888_margin = true;
      if (q.Get("iso3888_margin_kmh").is_object()) {
        JsonObjectReader m = q.Object("iso3888_margin_kmh");
        req.iso3888_margin_kmh = {m.Number("iso3888_1", -100.0, 100.0, "km/h"),
                                  m.Number("iso3888_2", -100.0, 100.0, "km/h")};
        m.Finish();
      } else {
        const double margin = q.Number("iso3888_margin_kmh", -100.0, 100.0, "km/h");
        req.iso3888_margin_kmh = {margin, margin};
      }
      if (spec.iso3888.empty()) {
        q.Fail("iso3888_margin_kmh", "needs evaluation.standard_tests.iso3888");
      }
    }
    if (q.Has("no_spin")) {
      const nlohmann::json& v = q.Get("no_spin");
      if (v.is_string() && v.get<std::string>() == "all") {
        req.no_spin = names;
      } else if (v.is_array()) {
        for (size_t i = 0; i < v.size(); ++i) {
          const std::string key = "no_spin[" + std::to_string(i) + "]";
          if (!v[i].is_string()) q.Fail(key, "expected a scenario name");
          check_name(q, key, v[i].get<std::string>());
          req.no_spin.push_back(v[i].get<std::string>());
        }
      } else {
        q.Fail("no_spin", "expected \"all\" or an array of scenario names");
      }
    }
    if (q.Has("max_wheel_lock_s")) {
      req.has_max_wheel_lock = true;
      req.max_wheel_lock_s = q.Number("max_wheel_lock_s", 0.001, 100.0, "s");
    }
    struct PerScenario {
      const char* section;
      std::vector<std::pair<std::string, double>>* list;
      double max;
      const char* unit;
      bool as_shipped;  // read on the corner that is the scenario as shipped
    };
    for (const PerScenario& l :
         {PerScenario{"peak_beta_rad", &req.peak_beta_rad, 3.2, "rad", false},
          PerScenario{"peak_beta_rad_nominal_plant", &req.peak_beta_rad_nominal_plant, 3.2, "rad",
                      false},
          PerScenario{"yaw_rate_rms_radps_nominal_plant", &req.yaw_rate_rms_radps_nominal_plant,
                      10.0, "rad/s", false},
          PerScenario{"peak_beta_rad_as_shipped", &req.peak_beta_rad_as_shipped, 3.2, "rad", true},
          PerScenario{"yaw_rate_rms_radps_as_shipped", &req.yaw_rate_rms_radps_as_shipped, 10.0,
                      "rad/s", true}}) {
      if (!q.Has(l.section)) continue;
      const UncertaintySet& set = spec.uncertainty;
      if (l.as_shipped && !set.corners.empty() && set.AsShippedCorner() == set.corners.size()) {
        q.Fail(l.section, "needs a corner of the uncertainty set (" + spec.uncertainty.file +
                              ") with \"plant_factors\": \"scenario\" and no friction offset: the "
                              "scenarios as shipped");
      }
      JsonObjectReader pb = q.Object(l.section);
      for (const std::string& key : pb.Keys()) {
        check_name(pb, key, key);
        l.list->push_back({key, pb.Number(key, 1e-6, l.max, l.unit)});
      }
      pb.Finish();
    }
    if (q.Has("iso7401_yaw_gain_floor")) {
      req.has_iso7401_gain_floor = true;
      req.iso7401_yaw_gain_floor = q.Number("iso7401_yaw_gain_floor", 0.0, 10.0);
      if (q.Has("iso7401_yaw_gain_of")) {
        req.iso7401_gain_of_neutral_steer =
            q.String("iso7401_yaw_gain_of", {"uncontrolled", "neutral_steer"}) == "neutral_steer";
      }
      if (!spec.iso7401)
        q.Fail("iso7401_yaw_gain_floor", "needs evaluation.standard_tests.iso7401");
    }
    if (q.Has("iso4138_max_ay_floor")) {
      req.has_iso4138_max_ay_floor = true;
      req.iso4138_max_ay_floor = q.Number("iso4138_max_ay_floor", 0.0, 2.0);
      if (!spec.iso4138) q.Fail("iso4138_max_ay_floor", "needs evaluation.standard_tests.iso4138");
    }
    q.Finish();
  }
}

void ReadSearch(JsonObjectReader& r, DesignSearch* search) {
  if (r.Has("search")) {
    JsonObjectReader s = r.Object("search");
    DesignSearch& d = *search;
    if (s.Has("algorithm")) {
      const std::string a = s.String("algorithm");
      const size_t plus = a.find('+');
      d.global_algorithm = a.substr(0, plus);
      d.local_algorithm = plus == std::string::npos ? "" : a.substr(plus + 1);
      if (d.global_algorithm.empty()) s.Fail("algorithm", "expected GLOBAL or GLOBAL+LOCAL");
    }
    d.max_evaluations = s.IntegerOr("max_evaluations", d.max_evaluations, 1, 10000000);
    d.seed = static_cast<unsigned>(s.IntegerOr("seed", static_cast<int>(d.seed), 0, 2147483647));
    d.time_budget_s = s.NumberOr("time_budget_s", d.time_budget_s, 0.0, 1e7, "s");
    d.global_share = s.NumberOr("global_share", d.global_share, 0.0, 1.0);
    d.fmvss126_critical_runs =
        s.IntegerOr("fmvss126_critical_runs", d.fmvss126_critical_runs, 1, 1000);
    s.Finish();
  }
}

}  // namespace

DesignSpec LoadDesignSpec(const std::string& path, const std::string& data_dir) {
  const nlohmann::json doc = ParseJsonFile(path);
  JsonObjectReader r(doc, path);
  DesignSpec spec;
  spec.file = path;
  spec.name = r.String("name");
  spec.description = r.StringOr("description", "");
  spec.start_controller = Resolve(path, r.String("start_controller"));
  ControllerSpec start = LoadControllerSpec(spec.start_controller);
  if (start.type == "none") r.Fail("start_controller", "the uncontrolled car has nothing to tune");
  ReadVariables(r, &start, &spec);
  ReadEvaluation(r, path, data_dir, &spec);
  ReadCostWeights(r, &spec.weights);
  ReadRequirements(r, &spec);
  ReadSearch(r, &spec.search);
  r.Finish();
  return spec;
}

void UseVehicle(DesignSpec* spec, const VehicleParamsd& vehicle, const std::string& vehicle_file) {
  for (Scenario& s : spec->scenarios) s = WithVehicle(s, vehicle, vehicle_file);
  spec->base = WithVehicle(spec->base, vehicle, vehicle_file);
  spec->vehicle_file = vehicle_file;
}

}  // namespace yawlab
