#include "control/io/controller_io.h"

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "model/io/errors.h"
#include "model/io/json_reader.h"
#include "model/units.h"

namespace yawlab {
namespace {

// The optional sections of a controller file. Their numeric keys come from NumericFields; the
// booleans, enums and degree-valued limits are read by hand below.
const std::vector<std::string> kSections = {"phase_plane", "slip_controller",   "observer",
                                            "upper_layer", "allocation",        "adaptation",
                                            "actuators",   "friction_estimator"};

void AddCommonFields(ControllerSpec* s, CoordinationConfig* c, SlipControllerConfig* slip,
                     ObserverConfig* o, FrictionBeliefConfig* mu, double* reference_tau,
                     std::vector<SpecField>* f) {
  f->push_back({"reference_time_constant_s", reference_tau, 0.001, 2.0, "s"});
  f->push_back({"phase_plane.beta_dot_coefficient_s", &c->beta_dot_coefficient_s, 0.0, 100.0, "s"});
  f->push_back({"phase_plane.beta_coefficient", &c->beta_coefficient, 0.0, 1000.0, ""});
  f->push_back({"phase_plane.chi_low", &c->chi_low, 0.0, 100.0, ""});
  f->push_back({"phase_plane.chi_high", &c->chi_high, 0.0, 100.0, ""});
  f->push_back({"slip_controller.k3_per_s", &slip->k3_per_s, 0.0, 10000.0, "1/s"});
  f->push_back({"slip_controller.phi3", &slip->phi3, 1e-5, 1.0, ""});
  f->push_back({"slip_controller.max_brake_slip", &slip->max_brake_slip, 0.005, 0.9, ""});
  f->push_back(
      {"slip_controller.max_front_brake_slip", &slip->max_front_brake_slip, 0.005, 0.9, ""});
  f->push_back(
      {"slip_controller.front_share_oversteer", &slip->front_share_oversteer, 0.0, 1.0, ""});
  f->push_back(
      {"slip_controller.front_share_understeer", &slip->front_share_understeer, 0.0, 1.0, ""});
  f->push_back({"slip_controller.slip_filter_time_constant_s", &slip->slip_filter_time_constant_s,
                1e-4, 1.0, "s"});
  f->push_back(
      {"slip_controller.min_yaw_moment_Nm", &slip->min_yaw_moment_Nm, 0.0, 10000.0, "N*m"});
  f->push_back({"observer.blend_time_constant_s", &o->blend_time_constant_s, 0.001, 100.0, "s"});
  f->push_back(
      {"observer.yaw_accel_time_constant_s", &o->yaw_accel_time_constant_s, 1e-4, 1.0, "s"});
  f->push_back({"observer.min_speed_mps", &o->min_speed_mps, 0.0, 30.0, "m/s"});
  FrictionEstimatorConfig& e = mu->estimator;
  f->push_back({"friction_estimator.initial_mu", &e.initial_mu, 0.05, 1.5, ""});
  f->push_back({"friction_estimator.max_mu", &e.max_mu, 0.05, 1.5, ""});
  f->push_back({"friction_estimator.min_mu", &e.min_mu, 0.01, 1.5, ""});
  f->push_back({"friction_estimator.saturation_share", &e.saturation_share, 0.05, 0.99, ""});
  f->push_back({"friction_estimator.min_slip_angle_rad", &e.min_slip_angle_rad, 1e-4, 0.5, "rad"});
  f->push_back({"friction_estimator.tracking_time_constant_s", &e.tracking_time_constant_s, 1e-3,
                10.0, "s"});
  f->push_back(
      {"friction_estimator.rise_time_constant_s", &e.rise_time_constant_s, 1e-3, 100.0, "s"});
  f->push_back({"friction_estimator.used_friction_time_constant_s",
                &e.used_friction_time_constant_s, 1e-3, 10.0, "s"});
  f->push_back({"actuators.brake_max_Nm", &s->limits.brake_max_Nm, 0.0, 20000.0, "N*m"});
  f->push_back(
      {"actuators.brake_rate_max_Nm_per_s", &s->limits.brake_rate_max_Nm_per_s, 1.0, 1e7, "N*m/s"});
}

// msmc's and mac's numeric fields.
std::vector<SpecField> BuiltinNumericFields(ControllerSpec* s) {
  std::vector<SpecField> f;
  if (s->type == "msmc") {
    MsmcConfig& m = s->msmc;
    f.push_back({"upper_layer.k1_radps", &m.k1_radps, 0.0, 1000.0, "rad/s"});
    f.push_back({"upper_layer.k2_radps2", &m.k2_radps2, 0.0, 10000.0, "rad/s^2"});
    f.push_back({"upper_layer.phi1_rad", &m.phi1_rad, 1e-6, 10.0, "rad"});
    f.push_back({"upper_layer.phi2_radps", &m.phi2_radps, 1e-6, 10.0, "rad/s"});
    f.push_back({"upper_layer.yaw_rate_filter_time_constant_s", &m.yaw_rate_filter_time_constant_s,
                 0.0, 1.0, "s"});
    f.push_back(
        {"upper_layer.oversteer_deadband_share", &m.oversteer_deadband_share, 0.0, 2.0, ""});
    f.push_back(
        {"upper_layer.understeer_deadband_share", &m.understeer_deadband_share, 0.0, 2.0, ""});
    f.push_back({"upper_layer.brake_engage_radps", &m.brake_engage_radps, 0.0, 2.0, "rad/s"});
    f.push_back({"upper_layer.reserve_friction", &m.reserve_friction, 0.0, 1.5, ""});
    f.push_back({"upper_layer.reserve_yaw_decel_radps2", &m.reserve_yaw_decel_radps2, 1e-3, 100.0,
                 "rad/s^2"});
    f.push_back({"upper_layer.reserve_sideslip_rad", &m.reserve_sideslip_rad, 0.0, 1.5, "rad"});
    f.push_back(
        {"upper_layer.reserve_time_constant_s", &m.reserve_time_constant_s, 0.0, 10.0, "s"});
    f.push_back({"upper_layer.brake_release_ratio", &m.brake_release_ratio, 0.0, 1.0, ""});
    f.push_back({"upper_layer.afs_rate_share", &m.afs_rate_share, 0.0, 1.0, ""});
    f.push_back({"allocation.beta_weight", &m.beta_weight, 0.0, 1e6, ""});
    f.push_back({"allocation.epsilon", &m.allocation_epsilon, 1e-12, 1.0, ""});
    f.push_back({"allocation.dyc_reference_force_N", &m.dyc_reference_force_N, 1.0, 1e6, "N"});
    AddCommonFields(s, &m.coordination, &m.slip, &m.observer, &m.friction,
                    &m.reference_time_constant_s, &f);
  } else if (s->type == "mac") {
    MacConfig& m = s->mac;
    f.push_back({"adaptation.gamma_front_per_rad2_s", &m.gamma_front_per_rad2_s, 0.0, 1e9, ""});
    f.push_back({"adaptation.gamma_rear_per_rad2_s", &m.gamma_rear_per_rad2_s, 0.0, 1e9, ""});
    f.push_back({"adaptation.normalisation_per_rad2", &m.normalisation_per_rad2, 0.0, 1e9, ""});
    f.push_back({"adaptation.min_stiffness_factor", &m.min_stiffness_factor, 0.01, 1.0, ""});
    f.push_back({"adaptation.max_stiffness_factor", &m.max_stiffness_factor, 1.0, 10.0, ""});
    f.push_back({"adaptation.min_excitation_rad", &m.min_excitation_rad, 0.0, 1.0, "rad"});
    f.push_back({"adaptation.k_beta_per_s", &m.k_beta_per_s, 0.0, 1000.0, "1/s"});
    f.push_back({"adaptation.k_r_per_s", &m.k_r_per_s, 0.0, 1000.0, "1/s"});
    f.push_back({"adaptation.yaw_rate_filter_time_constant_s", &m.yaw_rate_filter_time_constant_s,
                 0.0, 1.0, "s"});
    f.push_back({"allocation.beta_weight", &m.beta_weight, 0.0, 1e6, ""});
    f.push_back({"allocation.epsilon", &m.allocation_epsilon, 1e-12, 1.0, ""});
    f.push_back({"allocation.dyc_reference_force_N", &m.dyc_reference_force_N, 1.0, 1e6, "N"});
    AddCommonFields(s, &m.coordination, &m.slip, &m.observer, &m.friction,
                    &m.reference_time_constant_s, &f);
  }
  return f;
}

// msmc's and mac's keys (all but type, name, description and provenance).
void ReadBuiltin(JsonObjectReader& r, ControllerSpec* spec_out) {
  ControllerSpec& spec = *spec_out;
  const std::string& name_or_path = r.file();
  // friction_belief: "estimated" (default), "true" or a number.
  FrictionBeliefConfig belief;
  if (r.Has("friction_belief")) {
    const nlohmann::json& b = r.Get("friction_belief");
    if (b.is_string()) {
      belief.source = r.String("friction_belief", {"estimated", "true"}) == "true"
                          ? FrictionSource::kTrue
                          : FrictionSource::kEstimated;
    } else {
      belief.source = FrictionSource::kFixed;
      belief.fixed_mu = r.Number("friction_belief", 0.05, 1.5);
    }
  }
  // Sections: each optional; its numeric keys come from the field list.
  std::map<std::string, std::unique_ptr<JsonObjectReader>> sections;
  for (const std::string& name : kSections) {
    if (r.Has(name)) sections[name] = std::make_unique<JsonObjectReader>(r.Object(name));
  }
  const auto section = [&](const std::string& name) -> JsonObjectReader* {
    const auto it = sections.find(name);
    return it == sections.end() ? nullptr : it->second.get();
  };
  if (spec.type == "msmc") {
    for (const char* only_mac : {"adaptation"}) {
      if (section(only_mac))
        throw InputError(name_or_path + ": key '" + only_mac +
                         "' belongs to type \"mac\", not \"msmc\"");
    }
    const std::string mode = r.Has("coordination")
                                 ? r.String("coordination", {"paper", "bounded_beta", "full"})
                                 : std::string("bounded_beta");
    spec.msmc.mode = mode == "paper"  ? CoordinationMode::kPaper
                     : mode == "full" ? CoordinationMode::kFull
                                      : CoordinationMode::kBoundedBeta;
    const std::string placement = r.Has("gain_placement")
                                      ? r.String("gain_placement", {"inside", "outside"})
                                      : std::string("inside");
    spec.msmc.gain_placement =
        placement == "outside" ? GainPlacement::kOutside : GainPlacement::kInside;
    spec.msmc.reference_roll_steer = r.BoolOr("reference_roll_steer", false);
    if (r.Has("reference_dynamics")) {
      spec.msmc.reference_bicycle_dynamics =
          r.String("reference_dynamics", {"first_order", "bicycle"}) == "bicycle";
    }
    spec.msmc.friction.source = belief.source;
    spec.msmc.friction.fixed_mu = belief.fixed_mu;
  } else {
    for (const char* only_msmc : {"upper_layer"}) {
      if (section(only_msmc))
        throw InputError(name_or_path + ": key '" + only_msmc +
                         "' belongs to type \"msmc\", not \"mac\"");
    }
    if (r.Has("allocation_mode")) {
      const std::string mode = r.String("allocation_mode", {"paper", "weighted", "full"});
      spec.mac.allocation = mode == "full"    ? MacAllocation::kFull
                            : mode == "paper" ? MacAllocation::kPaper
                                              : MacAllocation::kWeighted;
    }
    spec.mac.friction.source = belief.source;
    spec.mac.friction.fixed_mu = belief.fixed_mu;
  }
  for (SpecField& f : BuiltinNumericFields(&spec)) {
    const std::string path = f.path;
    const size_t dot = path.find('.');
    if (dot == std::string::npos) {
      *f.value = r.NumberOr(path, *f.value, f.min, f.max, f.unit);
    } else if (JsonObjectReader* s = section(path.substr(0, dot))) {
      *f.value = s->NumberOr(path.substr(dot + 1), *f.value, f.min, f.max, f.unit);
    }
  }
  // The rest by hand: booleans, degrees, the rho ablation, the beta source.
  CoordinationConfig& coordination =
      spec.type == "msmc" ? spec.msmc.coordination : spec.mac.coordination;
  ObserverConfig& observer = spec.type == "msmc" ? spec.msmc.observer : spec.mac.observer;
  bool& true_beta = spec.type == "msmc" ? spec.msmc.use_true_beta : spec.mac.use_true_beta;
  if (JsonObjectReader* s = section("phase_plane")) {
    if (s->Has("boundary")) {
      coordination.boundary = s->String("boundary", {"vehicle", "fixed"}) == "fixed"
                                  ? PhasePlaneBoundary::kFixed
                                  : PhasePlaneBoundary::kVehicle;
    }
    if (s->Has("rho_fixed") && !s->Get("rho_fixed").is_null()) {
      coordination.rho_fixed = true;
      coordination.rho_fixed_value = s->Number("rho_fixed", 0.0, 1.0);
      if (coordination.rho_fixed_value != 0.0 && coordination.rho_fixed_value != 1.0) {
        throw InputError(name_or_path +
                         ": key 'phase_plane.rho_fixed': expected 0 (AFS only) or "
                         "1 (DYC only), got " +
                         FormatNumberForMessage(coordination.rho_fixed_value));
      }
    }
  }

  if (spec.type == "msmc") {
    if (JsonObjectReader* s = section("upper_layer"); s != nullptr && s->Has("sideslip_channel")) {
      spec.msmc.sideslip_channel =
          s->String("sideslip_channel", {"yaw_rate", "lateral_force"}) == "lateral_force"
              ? SideslipChannel::kLateralForce
              : SideslipChannel::kYawRate;
    }
  }
  const std::string problem = ControllerSpecProblem(spec);
  if (!problem.empty()) throw InputError(name_or_path + ": " + problem);
  if (JsonObjectReader* s = section("observer")) {
    observer.saturation_weighting =
        s->BoolOr("saturation_weighting", observer.saturation_weighting);
    if (s->Has("beta_source"))
      true_beta = s->String("beta_source", {"observer", "truth"}) == "truth";
  }
  if (JsonObjectReader* s = section("actuators")) {
    spec.limits.afs_max_rad =
        s->NumberOr("afs_max_deg", spec.limits.afs_max_rad / kDegToRad, 0.0, 45.0, "deg") *
        kDegToRad;
    spec.limits.afs_rate_max_radps =
        s->NumberOr("afs_rate_max_deg_per_s", spec.limits.afs_rate_max_radps / kDegToRad, 0.1,
                    10000.0, "deg/s") *
        kDegToRad;
  }
  spec.msmc.limits = spec.limits;
  spec.mac.limits = spec.limits;
  for (auto& [name, s] : sections) s->Finish();
}

void WriteBuiltin(const ControllerSpec& spec_in, nlohmann::json* j_out) {
  ControllerSpec spec = spec_in;  // BuiltinNumericFields wants pointers
  nlohmann::json& j = *j_out;
  const bool msmc = spec.type == "msmc";
  if (msmc) {
    j["coordination"] = CoordinationModeName(spec.msmc.mode);
    j["gain_placement"] = GainPlacementName(spec.msmc.gain_placement);
    j["reference_roll_steer"] = spec.msmc.reference_roll_steer;
    j["reference_dynamics"] = spec.msmc.reference_bicycle_dynamics ? "bicycle" : "first_order";
  } else {
    j["allocation_mode"] = MacAllocationName(spec.mac.allocation);
  }
  const FrictionBeliefConfig& belief = msmc ? spec.msmc.friction : spec.mac.friction;
  j["friction_belief"] = belief.source == FrictionSource::kFixed
                             ? nlohmann::json(belief.fixed_mu)
                             : nlohmann::json(FrictionSourceName(belief.source));
  for (const SpecField& f : BuiltinNumericFields(&spec)) {
    const std::string path = f.path;
    const size_t dot = path.find('.');
    if (dot == std::string::npos) {
      j[path] = *f.value;
    } else {
      j[path.substr(0, dot)][path.substr(dot + 1)] = *f.value;
    }
  }
  const CoordinationConfig& c = msmc ? spec.msmc.coordination : spec.mac.coordination;
  j["phase_plane"]["rho_fixed"] =
      c.rho_fixed ? nlohmann::json(c.rho_fixed_value) : nlohmann::json(nullptr);
  j["phase_plane"]["boundary"] = PhasePlaneBoundaryName(c.boundary);
  if (msmc) j["upper_layer"]["sideslip_channel"] = SideslipChannelName(spec.msmc.sideslip_channel);
  j["observer"]["saturation_weighting"] =
      msmc ? spec.msmc.observer.saturation_weighting : spec.mac.observer.saturation_weighting;
  j["observer"]["beta_source"] =
      (msmc ? spec.msmc.use_true_beta : spec.mac.use_true_beta) ? "truth" : "observer";
  j["actuators"]["afs_max_deg"] = spec.limits.afs_max_rad / kDegToRad;
  j["actuators"]["afs_rate_max_deg_per_s"] = spec.limits.afs_rate_max_radps / kDegToRad;
}

// The registry: types in registration order, msmc and mac first (registered on first use, so no
// static initialisation order matters).
struct Registry {
  std::mutex mutex;
  std::vector<std::pair<std::string, ControllerType>> types;
};

Registry& TheRegistry() {
  static Registry* registry = [] {
    auto* r = new Registry;  // never destroyed: a load may run while statics are destroyed
    ControllerType msmc;
    msmc.read = ReadBuiltin;
    msmc.write = WriteBuiltin;
    msmc.numeric_fields = BuiltinNumericFields;
    msmc.make = [](const ControllerSpec& spec) -> std::unique_ptr<Controller> {
      MsmcConfig config = spec.msmc;
      config.limits = spec.limits;
      return std::make_unique<MsmcController>(config, spec.name);
    };
    ControllerType mac = msmc;
    mac.make = [](const ControllerSpec& spec) -> std::unique_ptr<Controller> {
      MacConfig config = spec.mac;
      config.limits = spec.limits;
      return std::make_unique<MacController>(config, spec.name);
    };
    r->types.emplace_back("msmc", std::move(msmc));
    r->types.emplace_back("mac", std::move(mac));
    return r;
  }();
  return *registry;
}

// The type registered as `name`, or nullptr.
std::unique_ptr<ControllerType> FindType(const std::string& name) {
  Registry& registry = TheRegistry();
  std::lock_guard<std::mutex> lock(registry.mutex);
  for (const auto& [n, type] : registry.types) {
    if (n == name) return std::make_unique<ControllerType>(type);
  }
  return nullptr;
}

}  // namespace

void RegisterControllerType(const std::string& name, ControllerType type) {
  if (name.empty() || name == "none") {
    throw std::invalid_argument("RegisterControllerType: '" + name + "' cannot be a type name");
  }
  if (!type.read || !type.make) {
    throw std::invalid_argument("RegisterControllerType: type '" + name +
                                "' needs a read and a make function");
  }
  Registry& registry = TheRegistry();
  std::lock_guard<std::mutex> lock(registry.mutex);
  for (const auto& entry : registry.types) {
    if (entry.first == name) {
      throw std::invalid_argument("RegisterControllerType: type '" + name +
                                  "' is already registered");
    }
  }
  registry.types.emplace_back(name, std::move(type));
}

std::vector<std::string> ControllerTypeNames() {
  Registry& registry = TheRegistry();
  std::lock_guard<std::mutex> lock(registry.mutex);
  std::vector<std::string> names;
  for (const auto& entry : registry.types) names.push_back(entry.first);
  return names;
}

std::vector<SpecField> NumericFields(ControllerSpec* s) {
  const std::unique_ptr<ControllerType> type = FindType(s->type);
  if (type == nullptr || !type->numeric_fields) return {};
  return type->numeric_fields(s);
}

std::string ControllerSpecProblem(const ControllerSpec& spec) {
  if (spec.type != "msmc" && spec.type != "mac") return "";
  const bool msmc = spec.type == "msmc";
  const CoordinationConfig& c = msmc ? spec.msmc.coordination : spec.mac.coordination;
  if (!(c.chi_low < c.chi_high)) {
    return "key 'phase_plane.chi_high': must be greater than chi_low (" +
           FormatNumberForMessage(c.chi_low) + "), got " + FormatNumberForMessage(c.chi_high);
  }
  const FrictionEstimatorConfig& e = (msmc ? spec.msmc.friction : spec.mac.friction).estimator;
  if (!(e.min_mu <= e.initial_mu && e.initial_mu <= e.max_mu)) {
    return "key 'friction_estimator.initial_mu': must lie in [min_mu, max_mu] (" +
           FormatNumberForMessage(e.min_mu) + ", " + FormatNumberForMessage(e.max_mu) + "), got " +
           FormatNumberForMessage(e.initial_mu);
  }
  return "";
}

ControllerSpec LoadControllerSpec(const std::string& name_or_path, ProvenanceRead provenance) {
  ControllerSpec spec;
  if (name_or_path == "none") return spec;
  std::vector<std::string> skimmed;
  if (provenance == ProvenanceRead::kCheckOnly) skimmed.push_back("provenance");
  nlohmann::json doc = ParseJsonFile(name_or_path, skimmed);
  JsonObjectReader r(doc, name_or_path);
  spec.file = name_or_path;
  spec.type = r.String("type", ControllerTypeNames());
  spec.name = r.StringOr("name", spec.type);
  spec.description = r.StringOr("description", "");
  const bool has_provenance = r.Has("provenance");
  if (has_provenance && !r.Get("provenance").is_object()) {
    throw InputError(name_or_path + ": key 'provenance': expected an object");
  }
  const std::unique_ptr<ControllerType> type = FindType(spec.type);
  type->read(r, &spec);  // registered: String() checked it
  r.Finish();
  // Moved out of the document, which nothing reads any more: a copy would double the largest part
  // of a tuned controller's file in memory.
  if (has_provenance && provenance == ProvenanceRead::kKeep) {
    spec.provenance = std::move(doc["provenance"]);
  }
  return spec;
}

nlohmann::json ControllerSpecToJson(const ControllerSpec& spec) {
  nlohmann::json j = nlohmann::json::object();
  if (spec.type == "none") {
    j["type"] = "none";
    return j;
  }
  j["type"] = spec.type;
  j["name"] = spec.name;
  if (!spec.description.empty()) j["description"] = spec.description;
  const std::unique_ptr<ControllerType> type = FindType(spec.type);
  if (type != nullptr && type->write) {
    type->write(spec, &j);
  } else if (spec.settings.is_object()) {
    for (const auto& [key, value] : spec.settings.items()) j[key] = value;
  }
  if (!spec.provenance.is_null()) j["provenance"] = spec.provenance;
  return j;
}

std::unique_ptr<Controller> MakeController(const ControllerSpec& spec) {
  if (spec.type == "none") return std::make_unique<NoController>();
  const std::unique_ptr<ControllerType> type = FindType(spec.type);
  if (type == nullptr) {
    throw std::invalid_argument("MakeController: controller type '" + spec.type +
                                "' is not registered");
  }
  return type->make(spec);
}

}  // namespace yawlab
