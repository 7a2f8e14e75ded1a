// Fuzz target for scenario files (sim/io/scenario_io.h): the input is the content of a scenario
// file. It is written into a folder laid out like the repository, so that the relative references
// the seeds make resolve and the loader gets past the vehicle into the rest of the file:
//
//   WORK/data/vehicles/paper_sedan.json                 (../../../data/vehicles/..., the corpus)
//   WORK/tests/data/vehicles/paper_sedan.json           (../vehicles/..., the shipped scenarios)
//   WORK/tests/data/malformed/{vehicle_*.json,*.csv}    (the malformed corpus' vehicles and tables)
//   WORK/tests/data/malformed/steer_table.csv           (a valid steering table)
//   WORK/tests/data/malformed/scenario.json             (the input)
//
// The loader may reject the input only with an InputError; a scenario it accepts must give a
// finite steering angle and friction at every time, and a plant. Anything else aborts.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <string>

#include "fuzz/fuzz_support.h"
#include "model/io/errors.h"
#include "sim/io/scenario_io.h"

namespace yawlab {
namespace {

namespace fs = std::filesystem;

std::string InputPath() { return fuzz::WorkDir() + "/tests/data/malformed/scenario.json"; }

void Copy(const fs::path& from, const fs::path& to) {
  std::error_code error;
  fs::create_directories(to.parent_path(), error);
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, error);
  if (error)
    fuzz::Die("cannot copy " + from.string() + " to " + to.string() + ": " + error.message());
}

void SetUpWorkDir() {
  const fs::path work = fuzz::WorkDir();
  const fs::path sedan = fs::path(YAWLAB_DATA_DIR) / "vehicles" / "paper_sedan.json";
  Copy(sedan, work / "data" / "vehicles" / "paper_sedan.json");
  Copy(sedan, work / "tests" / "data" / "vehicles" / "paper_sedan.json");
  const fs::path malformed = work / "tests" / "data" / "malformed";
  for (const fs::directory_entry& entry : fs::directory_iterator(YAWLAB_MALFORMED_DIR)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("vehicle_", 0) == 0 || entry.path().extension() == ".csv") {
      Copy(entry.path(), malformed / name);
    }
  }
  const std::string table = "t_s,steer_sw_deg\n0,0\n1,0\n1.5,90\n3,-90\n4,0\n";
  fuzz::WriteFile((malformed / "steer_table.csv").string(), table.data(), table.size());

  // The layout must let a shipped scenario load, or the fuzzer would never get past the vehicle.
  const fs::path shipped = fs::path(YAWLAB_DATA_DIR) / "scenarios" / "jturn_slippery.json";
  Copy(shipped, InputPath());
  try {
    LoadScenario(InputPath());
  } catch (const std::exception& e) {
    fuzz::Die(std::string("the shipped scenario does not load in the work folder: ") + e.what());
  }
}

void CheckLoaded(const Scenario& scenario) {
  scenario.Plant();
  const int kSamples = 64;
  for (int i = 0; i <= kSamples; ++i) {
    const double t_s = scenario.duration_s * i / kSamples;
    const double steer_deg = scenario.steering.SteerSwDeg(t_s);
    if (!std::isfinite(steer_deg))
      fuzz::Die("non-finite steering angle at t = " + std::to_string(t_s));
    const double x_m = scenario.initial_speed_mps * t_s;
    for (const bool left : {true, false}) {
      const double mu = scenario.friction.At(t_s, x_m, left);
      if (!std::isfinite(mu) || mu <= 0.0) fuzz::Die("bad friction at t = " + std::to_string(t_s));
    }
  }
  if (!std::isfinite(scenario.steering.EndOfMotion_s()))
    fuzz::Die("non-finite end of the steering");
}

}  // namespace
}  // namespace yawlab

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  yawlab::SetUpWorkDir();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = yawlab::InputPath();
  yawlab::fuzz::WriteFile(path, data, size);
  yawlab::fuzz::ExpectOnlyInputErrors(path,
                                      [&] { yawlab::CheckLoaded(yawlab::LoadScenario(path)); });
  return 0;
}
