// Fuzz target for scenario files (model/io/scenario_io.h): the input is the content of a scenario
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
#include <stdlib.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "model/io/errors.h"
#include "model/io/scenario_io.h"

namespace yawlab {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Die(const std::string& message) {
  std::fprintf(stderr, "scenario_fuzzer: %s\n", message.c_str());
  std::abort();
}

// This process' work folder (WorkDir), never freed: the exit handler still needs it.
const std::string* work_dir = nullptr;

void RemoveWorkDir() {
  std::error_code ignored;
  fs::remove_all(*work_dir, ignored);
}

// A fresh folder for this process, removed at exit, where the input is written.
const std::string& WorkDir() {
  if (work_dir == nullptr) {
    std::string pattern = (fs::temp_directory_path() / "yawlab-fuzz-scenario-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) Die("cannot create a temporary folder");
    work_dir = new std::string(pattern);
    std::atexit(RemoveWorkDir);
  }
  return *work_dir;
}

std::string InputPath() { return WorkDir() + "/tests/data/malformed/scenario.json"; }

void WriteFile(const std::string& path, const char* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
  out.close();
  if (!out) Die("cannot write " + path);
}

void Copy(const fs::path& from, const fs::path& to) {
  std::error_code error;
  fs::create_directories(to.parent_path(), error);
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, error);
  if (error) Die("cannot copy " + from.string() + " to " + to.string() + ": " + error.message());
}

void SetUpWorkDir() {
  const fs::path work = WorkDir();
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
  WriteFile((malformed / "steer_table.csv").string(), table.data(), table.size());

  // The layout must let a shipped scenario load, or the fuzzer would never get past the vehicle.
  const fs::path shipped = fs::path(YAWLAB_DATA_DIR) / "scenarios" / "jturn_slippery.json";
  Copy(shipped, InputPath());
  try {
    LoadScenario(InputPath());
  } catch (const std::exception& e) {
    Die(std::string("the shipped scenario does not load in the work folder: ") + e.what());
  }
}

void CheckLoaded(const Scenario& scenario) {
  scenario.Plant();
  const int kSamples = 64;
  for (int i = 0; i <= kSamples; ++i) {
    const double t_s = scenario.duration_s * i / kSamples;
    const double steer_deg = scenario.steering.SteerSwDeg(t_s);
    if (!std::isfinite(steer_deg)) Die("non-finite steering angle at t = " + std::to_string(t_s));
    const double x_m = scenario.initial_speed_mps * t_s;
    for (const bool left : {true, false}) {
      const double mu = scenario.friction.At(t_s, x_m, left);
      if (!std::isfinite(mu) || mu <= 0.0) Die("bad friction at t = " + std::to_string(t_s));
    }
  }
  if (!std::isfinite(scenario.steering.EndOfMotion_s())) Die("non-finite end of the steering");
}

}  // namespace
}  // namespace yawlab

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  yawlab::SetUpWorkDir();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = yawlab::InputPath();
  yawlab::WriteFile(path, reinterpret_cast<const char*>(data), size);
  try {
    yawlab::CheckLoaded(yawlab::LoadScenario(path));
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
