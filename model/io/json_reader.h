// Strict JSON reading: parse a file with positioned errors, then walk its objects key by key.
//
// Every file format of yawlab (vehicles, scenarios, controllers, uncertainty sets) is a JSON object
// whose keys carry units. JsonObjectReader reads one object: each getter checks presence, type and
// range and throws InputError with the file, the dotted key path (`friction.zones[2].mu`) and what
// was expected and found. Finish() then rejects every key nobody asked for, suggesting the nearest
// valid one, so a typo never silently falls back to a default:
//
//   const nlohmann::json root = ParseJsonFile(path);  // must outlive the readers
//   JsonObjectReader r(root, path);
//   const double duration_s = r.Number("duration_s", 0.01, 600, "s");
//   JsonObjectReader friction = r.Object("friction");
//   ...
//   friction.Finish();
//   r.Finish();
//
// Each reader checks only its own keys: call Finish() on every reader, sub-objects included.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "model/io/errors.h"

namespace yawlab {

// Reads and parses a JSON file. Throws InputError naming the file for a missing or unreadable file,
// an empty file, a truncated or otherwise invalid document (with line:column), a number too large
// for a double, and a key repeated within one object (nlohmann would silently keep the last one).
// The value of a top-level key named in `skimmed_keys` is checked in full but not stored: an object
// or array reads back empty, a scalar as itself (for a record the caller does not read).
nlohmann::json ParseJsonFile(const std::string& path,
                             const std::vector<std::string>& skimmed_keys = {});

// Parses JSON text as if it were the content of `file` (for tests and embedded defaults).
nlohmann::json ParseJsonText(const std::string& text, const std::string& file,
                             const std::vector<std::string>& skimmed_keys = {});

// The candidate closest to `name` (optimal string alignment distance, a transposition counts one,
// case ignored), or "" if none is close enough to be a plausible typo. A candidate that extends
// `name` by a unit suffix (`mass` -> `mass_kg`) always counts as close.
std::string NearestName(const std::string& name, const std::vector<std::string>& candidates);

// Formats a number for messages: shortest form that reads back the same, at most 10 digits
// (720, 0.01, 1e-05, 22.2222222222).
std::string FormatNumberForMessage(double value);

class JsonObjectReader {
 public:
  // `value` must be a JSON object (else InputError) and must outlive the reader and every reader
  // made from it. `key_prefix` is the dotted path of `value` in its file ("" for the top level).
  JsonObjectReader(const nlohmann::json& value, std::string file, std::string key_prefix = "");
  // A reader keeps a pointer to its object: a temporary would dangle.
  JsonObjectReader(const nlohmann::json&& value, std::string file,
                   std::string key_prefix = "") = delete;

  // A required finite number in [min, max] (JSON integers are accepted; booleans, strings, null,
  // NaN and infinities are not). `unit` ("s", "deg", ...) is only for the messages.
  double Number(const std::string& key, double min, double max, const std::string& unit = "");
  // The same, but `default_value` when the key is absent (the default is not range-checked).
  double NumberOr(const std::string& key, double default_value, double min, double max,
                  const std::string& unit = "");
  // A required integer in [min, max] (an integral floating value such as 3.0 is accepted).
  int Integer(const std::string& key, int min, int max, const std::string& unit = "");
  int IntegerOr(const std::string& key, int default_value, int min, int max,
                const std::string& unit = "");
  // A required string; the second form also requires it to be one of `allowed` (the message lists
  // them and suggests the nearest).
  std::string String(const std::string& key);
  std::string String(const std::string& key, const std::vector<std::string>& allowed);
  std::string StringOr(const std::string& key, const std::string& default_value);
  bool Bool(const std::string& key);
  bool BoolOr(const std::string& key, bool default_value);
  // A required sub-object, read by its own reader (call its Finish()).
  JsonObjectReader Object(const std::string& key);
  // A required array of objects with at least `min_size` elements; element i has the key path
  // `key[i]`.
  std::vector<JsonObjectReader> ObjectArray(const std::string& key, size_t min_size = 0);
  // A required array of finite numbers, each in [min, max], with at least `min_size` elements.
  std::vector<double> NumberArray(const std::string& key, double min, double max,
                                  const std::string& unit = "", size_t min_size = 0);

  // Whether the object has `key` (which then counts as a valid key for Finish's suggestions, but
  // is not consumed).
  bool Has(const std::string& key);
  // Marks `key` as read, for values the caller interprets itself via Get() (e.g. a key that may be
  // a string or an object). Throws InputError if it is absent.
  const nlohmann::json& Get(const std::string& key);
  // Every key of the object, in the object's order (for maps keyed by name, like plant_factors).
  std::vector<std::string> Keys() const;

  // Throws InputError for the first key that no getter consumed, with the nearest valid key, e.g.
  //   x.json: unknown key 'friction.frictoin_coefficient' (did you mean 'friction_coefficient'?)
  void Finish() const;

  // Throws InputError "FILE: key 'PATH': MESSAGE" (for checks the caller makes across keys).
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  // The dotted path of `key` in this object ("friction.friction_coefficient").
  std::string KeyPath(const std::string& key) const;
  const std::string& file() const { return file_; }
  const std::string& key_prefix() const { return key_prefix_; }

 private:
  // The value of `key`, marked consumed; nullptr if absent (the key still becomes valid).
  const nlohmann::json* Find(const std::string& key);
  // The value of a required key; throws a missing-key error whose parenthesis is `expected`, or,
  // for a text that costs formatting (a range), the text `expected()` returns, called only then.
  const nlohmann::json& Require(const std::string& key, const std::string& expected);
  const nlohmann::json& Require(const std::string& key,
                                const std::function<std::string()>& expected);
  // That error (an unknown key that looks like a typo of `key` is named instead).
  [[noreturn]] void FailMissing(const std::string& key, const std::string& expected) const;
  double CheckNumber(const std::string& key, const nlohmann::json& value, double min, double max,
                     const std::string& unit) const;
  int CheckInteger(const std::string& key, const nlohmann::json& value, int min, int max,
                   const std::string& unit) const;
  [[noreturn]] void FailType(const std::string& key, const std::string& expected,
                             const nlohmann::json& found) const;

  const nlohmann::json* object_;
  std::string file_;
  std::string key_prefix_;
  std::set<std::string> consumed_;
  std::vector<std::string> known_;  // every key asked for, in order (Finish's suggestions)
};

}  // namespace yawlab
