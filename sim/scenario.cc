#include "sim/scenario.h"

#include <stdexcept>

namespace yawlab {

VehicleParamsd ApplyFactors(const VehicleParamsd& params,
                            const std::map<std::string, double>& factors) {
  VehicleParamsd out = params;
  for (const auto& item : factors) {
    const std::string& name = item.first;  // (a structured binding cannot be captured in C++17)
    const double factor = item.second;
    // An old single tire key (kFieldShorthands) scales both axles' fields.
    std::string front = name, rear;
    for (const FieldShorthand& s : kFieldShorthands) {
      if (name == s.name) {
        front = s.front;
        rear = s.rear;
      }
    }
    bool found = false;
    out.Visit([&](const char* field_name, double& value, const FieldInfo&) {
      if (front == field_name || rear == field_name) {
        value *= factor;
        found = true;
      }
    });
    if (!found) throw std::invalid_argument("unknown vehicle field '" + name + "'");
  }
  return out;
}

VehicleParamsd Scenario::Plant() const { return ApplyFactors(vehicle, plant_factors); }

}  // namespace yawlab
