// Fuzz target for vehicle files (model/io/vehicle_io.h): the input is the content of a vehicle
// file. The loader may reject it only with an InputError; a vehicle it accepts must also survive
// the save/load round trip bit for bit (VehicleToJson promises that). Anything else aborts.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz/fuzz_support.h"
#include "model/io/errors.h"
#include "model/io/json_reader.h"
#include "model/io/vehicle_io.h"

namespace yawlab {
namespace {

std::vector<double> Fields(const VehicleParamsd& params) {
  std::vector<double> values;
  params.Visit([&](const char*, const double& x, const FieldInfo&) { values.push_back(x); });
  return values;
}

void CheckRoundTrip(const NamedVehicle& loaded, const std::string& path) {
  const std::string saved = VehicleToJson(loaded.params, loaded.name, loaded.description);
  NamedVehicle again;
  try {
    again = ReadNamedVehicle(ParseJsonText(saved, path), path);
  } catch (const InputError& e) {
    fuzz::Die(std::string("a loaded vehicle does not load back after saving: ") + e.what());
  }
  if (again.name != loaded.name || again.description != loaded.description ||
      Fields(again.params) != Fields(loaded.params)) {
    fuzz::Die("a loaded vehicle changes in the save/load round trip:\n" + saved);
  }
}

}  // namespace
}  // namespace yawlab

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = yawlab::fuzz::WorkDir() + "/vehicle.json";
  yawlab::fuzz::WriteFile(path, data, size);
  yawlab::fuzz::ExpectOnlyInputErrors(
      path, [&] { yawlab::CheckRoundTrip(yawlab::LoadNamedVehicle(path), path); });
  return 0;
}
