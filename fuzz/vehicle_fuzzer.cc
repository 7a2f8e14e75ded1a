// Fuzz target for vehicle files (model/io/vehicle_io.h): the input is the content of a vehicle
// file. The loader may reject it only with an InputError; a vehicle it accepts must also survive
// the save/load round trip bit for bit (VehicleToJson promises that). Anything else aborts.
#include <stdlib.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "model/io/errors.h"
#include "model/io/json_reader.h"
#include "model/io/vehicle_io.h"

namespace yawlab {
namespace {

[[noreturn]] void Die(const std::string& message) {
  std::fprintf(stderr, "vehicle_fuzzer: %s\n", message.c_str());
  std::abort();
}

// This process' work folder (WorkDir), never freed: the exit handler still needs it.
const std::string* work_dir = nullptr;

void RemoveWorkDir() {
  std::error_code ignored;
  std::filesystem::remove_all(*work_dir, ignored);
}

// A fresh folder for this process, removed at exit, where the input is written.
const std::string& WorkDir() {
  if (work_dir == nullptr) {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "yawlab-fuzz-vehicle-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) Die("cannot create a temporary folder");
    work_dir = new std::string(pattern);
    std::atexit(RemoveWorkDir);
  }
  return *work_dir;
}

void WriteFile(const std::string& path, const uint8_t* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) Die("cannot write " + path);
}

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
    Die(std::string("a loaded vehicle does not load back after saving: ") + e.what());
  }
  if (again.name != loaded.name || again.description != loaded.description ||
      Fields(again.params) != Fields(loaded.params)) {
    Die("a loaded vehicle changes in the save/load round trip:\n" + saved);
  }
}

}  // namespace
}  // namespace yawlab

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = yawlab::WorkDir() + "/vehicle.json";
  yawlab::WriteFile(path, data, size);
  try {
    const yawlab::NamedVehicle vehicle = yawlab::LoadNamedVehicle(path);
    yawlab::CheckRoundTrip(vehicle, path);
  } catch (const yawlab::InputError& e) {
    // Expected: bad input, reported to the user with the file named.
    if (std::string(e.what()).find(path) == std::string::npos) {
      yawlab::Die(std::string("an InputError that does not name the file: ") + e.what());
    }
  } catch (const std::exception& e) {
    yawlab::Die(std::string("not an InputError: ") + e.what());
  }
  return 0;
}
