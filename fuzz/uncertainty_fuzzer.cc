// Fuzz target for uncertainty sets (tuning/uncertainty.h): the input is the content of an
// uncertainty file. The loader may reject it only with an InputError; a set it accepts must give
// its factor and friction-offset ranges, and every corner must apply to a shipped scenario and give
// a plant with finite fields. Anything else aborts.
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
#include "tuning/uncertainty.h"

namespace yawlab {
namespace {

[[noreturn]] void Die(const std::string& message) {
  std::fprintf(stderr, "uncertainty_fuzzer: %s\n", message.c_str());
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
        (std::filesystem::temp_directory_path() / "yawlab-fuzz-uncertainty-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) Die("cannot create a temporary folder");
    work_dir = new std::string(pattern);
    std::atexit(RemoveWorkDir);
  }
  return *work_dir;
}

void WriteFile(const std::string& path, const char* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
  out.close();
  if (!out) Die("cannot write " + path);
}

// The scenario the corners are applied to (loaded once).
const Scenario& BaseScenario() {
  static const Scenario* const scenario =
      new Scenario(LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/jturn_slippery.json"));
  return *scenario;
}

void CheckLoaded(const UncertaintySet& set) {
  for (const auto& [field, range] : set.FactorRanges()) {
    if (!(range.first <= range.second)) Die("empty factor range for " + field);
  }
  const auto offsets = set.FrictionOffsetRange();
  if (!(offsets.first <= offsets.second)) Die("empty friction offset range");
  for (const UncertaintyCorner& corner : set.corners) {
    const Scenario scenario = ApplyCorner(BaseScenario(), corner);
    scenario.Plant().Visit([&](const char* name, const double& value, const FieldInfo&) {
      if (!std::isfinite(value)) Die(std::string("non-finite plant field ") + name);
    });
    if (!(scenario.friction.mu >= 0.05)) Die("corner friction below the floor of 0.05");
  }
}

}  // namespace
}  // namespace yawlab

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  yawlab::BaseScenario();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = yawlab::WorkDir() + "/uncertainty.json";
  yawlab::WriteFile(path, reinterpret_cast<const char*>(data), size);
  try {
    yawlab::CheckLoaded(yawlab::LoadUncertaintySet(path));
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
