// Fuzz target for controller files (control/io/controller_io.h): the input is the content of a
// controller file. The loader may reject it only with an InputError. A controller it accepts must
// save (ControllerSpecToJson) to a file that loads back to the same controller (numbers equal to
// 1e-12 relative: the degree-valued limits go through a unit conversion), and must construct
// (MakeController). Anything else aborts.
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "control/io/controller_io.h"
#include "model/io/errors.h"

namespace yawlab {
namespace {

[[noreturn]] void Die(const std::string& message) {
  std::fprintf(stderr, "controller_fuzzer: %s\n", message.c_str());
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
        (std::filesystem::temp_directory_path() / "yawlab-fuzz-controller-XXXXXX").string();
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

// Whether two saved controllers are the same: same structure, equal strings and booleans, numbers
// equal to 1e-12 relative.
bool Same(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return std::abs(x - y) <= 1e-12 * std::max(std::abs(x), std::abs(y));
  }
  if (a.type() != b.type() || a.size() != b.size()) return false;
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      const auto other = b.find(it.key());
      if (other == b.end() || !Same(*it, *other)) return false;
    }
    return true;
  }
  if (a.is_array()) {
    for (size_t i = 0; i < a.size(); ++i) {
      if (!Same(a[i], b[i])) return false;
    }
    return true;
  }
  return a == b;
}

void CheckLoaded(const ControllerSpec& spec) {
  const nlohmann::json saved = ControllerSpecToJson(spec);
  const std::string path = WorkDir() + "/saved.json";
  const std::string text = saved.dump(2) + "\n";
  WriteFile(path, text.data(), text.size());
  nlohmann::json again;
  try {
    again = ControllerSpecToJson(LoadControllerSpec(path));
  } catch (const InputError& e) {
    Die(std::string("a loaded controller does not load back after saving: ") + e.what() + "\n" +
        text);
  }
  if (!Same(saved, again)) {
    Die("a loaded controller changes in the save/load round trip:\n" + text + "\nthen\n" +
        again.dump(2));
  }
  if (MakeController(spec) == nullptr) Die("MakeController returned nothing");
}

}  // namespace
}  // namespace yawlab

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = yawlab::WorkDir() + "/controller.json";
  yawlab::WriteFile(path, reinterpret_cast<const char*>(data), size);
  try {
    yawlab::CheckLoaded(yawlab::LoadControllerSpec(path));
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
