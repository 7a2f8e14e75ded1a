// Fuzz target for controller files (control/io/controller_io.h): the input is the content of a
// controller file. The loader may reject it only with an InputError. A controller it accepts must
// save (ControllerSpecToJson) to a file that loads back to the same controller (numbers equal to
// 1e-12 relative: the degree-valued limits go through a unit conversion), and must construct
// (MakeController). Loaded with the provenance only checked (ProvenanceRead::kCheckOnly), the same
// input must give the same error, or the same controller without its provenance. Anything else
// aborts.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "control/io/controller_io.h"
#include "fuzz/fuzz_support.h"
#include "model/io/errors.h"

namespace yawlab {
namespace {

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
  const std::string path = fuzz::WorkDir() + "/saved.json";
  const std::string text = saved.dump(2) + "\n";
  fuzz::WriteFile(path, text.data(), text.size());
  nlohmann::json again;
  try {
    again = ControllerSpecToJson(LoadControllerSpec(path));
  } catch (const InputError& e) {
    fuzz::Die(std::string("a loaded controller does not load back after saving: ") + e.what() +
              "\n" + text);
  }
  if (!Same(saved, again)) {
    fuzz::Die("a loaded controller changes in the save/load round trip:\n" + text + "\nthen\n" +
              again.dump(2));
  }
  if (MakeController(spec) == nullptr) fuzz::Die("MakeController returned nothing");
}

// Loads `path` keeping the provenance, and again only checking it; the two must agree.
void LoadBothWays(const std::string& path) {
  std::string checked_error;
  nlohmann::json checked;
  try {
    checked = ControllerSpecToJson(LoadControllerSpec(path, ProvenanceRead::kCheckOnly));
  } catch (const InputError& e) {
    checked_error = e.what();
  }
  ControllerSpec kept;
  try {
    kept = LoadControllerSpec(path);
  } catch (const InputError& e) {
    if (checked_error != e.what()) {
      fuzz::Die(std::string("the provenance-checking load says \"") + checked_error +
                "\" where the full load says \"" + e.what() + "\"");
    }
    throw;
  }
  if (!checked_error.empty()) {
    fuzz::Die("only the provenance-checking load rejects the file: " + checked_error);
  }
  nlohmann::json without = ControllerSpecToJson(kept);
  without.erase("provenance");
  if (checked != without) fuzz::Die("the provenance-checking load gives another controller");
  CheckLoaded(kept);
}

}  // namespace
}  // namespace yawlab

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = yawlab::fuzz::WorkDir() + "/controller.json";
  yawlab::fuzz::WriteFile(path, data, size);
  yawlab::fuzz::ExpectOnlyInputErrors(path, [&] { yawlab::LoadBothWays(path); });
  return 0;
}
