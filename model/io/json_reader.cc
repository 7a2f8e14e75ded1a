#include "model/io/json_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "model/io/read_file.h"

namespace yawlab {
namespace {

using nlohmann::json;

// Line and column (both 1-based) of the character at byte `offset` of `text`.
std::pair<int, int> LineColumn(const std::string& text, size_t offset) {
  offset = std::min(offset, text.size());
  int line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return {line, static_cast<int>(offset - line_start) + 1};
}

std::string Position(const std::string& file, const std::string& text, size_t offset) {
  const auto [line, column] = LineColumn(text, offset);
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

// nlohmann's parse_error text without its "[json.exception...] parse error at line L, column C: "
// prefix (we print the position ourselves, in the compiler's FILE:LINE:COLUMN form).
std::string ParseErrorDetail(const std::string& what) {
  std::string detail = what;
  const size_t bracket = detail.find("] ");
  if (detail.rfind("[json.exception.", 0) == 0 && bracket != std::string::npos) {
    detail = detail.substr(bracket + 2);
  }
  if (detail.rfind("parse error", 0) == 0) {
    const size_t colon = detail.find(": ");
    if (colon != std::string::npos) detail = detail.substr(colon + 2);
  }
  return detail;
}

// Builds the document as nlohmann's parser does, and rejects a key repeated within one object (the
// parser would keep the last one), naming the repeated key by its full path, and nesting deeper
// than kMaxNesting. A SAX handler: the duplicate test is a lookup in the object being built, or,
// inside a skimmed value (which is not built), in the keys seen so far of that object.
class CheckedDomBuilder {
 public:
  static constexpr size_t kMaxNesting = 100;
  CheckedDomBuilder(const std::string& file, const std::vector<std::string>& skimmed_keys)
      : file_(file), skimmed_keys_(skimmed_keys) {}
  json Take() { return std::move(root_); }

  bool null() { return Add(nullptr); }
  bool boolean(bool value) { return Add(value); }
  bool number_integer(json::number_integer_t value) { return Add(value); }
  bool number_unsigned(json::number_unsigned_t value) { return Add(value); }
  bool number_float(json::number_float_t value, const std::string&) { return Add(value); }
  bool string(std::string& value) { return Add(std::move(value)); }
  bool binary(json::binary_t& value) { return Add(json::binary(std::move(value))); }
  bool start_object(std::size_t) { return Open(json::value_t::object); }
  bool start_array(std::size_t) { return Open(json::value_t::array); }
  bool end_object() { return Close(); }
  bool end_array() { return Close(); }
  bool key(std::string& name) {
    Frame& top = frames_.back();
    top.key = std::move(name);
    bool repeated = false;
    if (top.value != nullptr) {
      repeated = top.value->contains(top.key);
    } else {  // a skimmed object keeps only its keys
      repeated =
          std::find(top.seen_keys.begin(), top.seen_keys.end(), top.key) != top.seen_keys.end();
      top.seen_keys.push_back(top.key);
    }
    if (repeated) {
      throw InputError(file_ + ": duplicate key '" + Path() +
                       "' (a key may appear only once in an object)");
    }
    return true;
  }
  template <class Exception>
  bool parse_error(std::size_t, const std::string&, const Exception& e) {
    throw e;  // as nlohmann's own parser does: ParseJsonText turns it into a message
  }

 private:
  struct Frame {
    json* value;      // the object or array being read; null inside a skimmed value
    bool is_object;   // else an array
    std::string key;  // object: the key being read
    int index;        // array: the element being read
    std::vector<std::string> seen_keys;  // a skimmed object: its keys so far
  };

  // Whether the value being read is that of a skimmed top-level key, or lies inside one.
  bool Skimming() const {
    if (frames_.empty()) return false;
    const Frame& top = frames_.back();
    if (top.value == nullptr) return true;
    return frames_.size() == 1 && top.is_object &&
           std::find(skimmed_keys_.begin(), skimmed_keys_.end(), top.key) != skimmed_keys_.end();
  }

  // Puts a value where the innermost container expects it; returns it (null inside a skimmed
  // value, where nothing is stored).
  template <class Value>
  json* Place(Value&& value) {
    if (frames_.empty()) {
      root_ = json(std::forward<Value>(value));
      return &root_;
    }
    Frame& top = frames_.back();
    if (top.value == nullptr) {
      if (!top.is_object) ++top.index;
      return nullptr;
    }
    if (top.value->is_array()) {
      ++top.index;
      auto& array = top.value->get_ref<json::array_t&>();
      array.emplace_back(std::forward<Value>(value));
      return &array.back();
    }
    auto& object = top.value->get_ref<json::object_t&>();
    return &object.emplace(top.key, std::forward<Value>(value))
                .first->second;  // the key stays for Path
  }
  template <class Value>
  bool Add(Value&& value) {
    Place(std::forward<Value>(value));
    return true;
  }
  bool Open(json::value_t kind) {
    // No yawlab file nests deeper than a few levels; nlohmann's dump() and copies recurse once per
    // level, so a file nested tens of thousands deep would overflow the stack.
    if (frames_.size() >= kMaxNesting) {
      throw InputError(file_ + ": invalid JSON: arrays and objects nested deeper than " +
                       std::to_string(kMaxNesting) + " levels");
    }
    // A skimmed container is stored empty at the top level; what it holds is checked, not stored.
    const bool skimmed = Skimming();
    json* placed = Place(json(kind));
    frames_.push_back(Frame{skimmed ? nullptr : placed, kind == json::value_t::object, "", -1, {}});
    return true;
  }
  bool Close() {
    frames_.pop_back();
    return true;
  }

  // The path of the key being read in the innermost object.
  std::string Path() const {
    std::string path;
    for (const Frame& frame : frames_) {
      if (frame.is_object) {
        path += (path.empty() ? "" : ".") + frame.key;
      } else {
        path += "[" + std::to_string(frame.index) + "]";
      }
    }
    return path;
  }

  std::string file_;
  const std::vector<std::string>& skimmed_keys_;
  json root_;
  std::vector<Frame> frames_;
};

std::string Lower(const std::string& s) {
  std::string out = s;
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Optimal string alignment distance (Levenshtein plus adjacent transpositions).
int EditDistance(const std::string& a, const std::string& b) {
  const size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (size_t i = 1; i <= n; ++i) {
    for (size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

bool IsUnitless(const std::string& unit) { return unit.empty() || unit == "1"; }

// "a number in [0.01, 600]", "a number >= 0" ("a finite number" without bounds).
std::string RangeText(double min, double max, const std::string& noun = "a number") {
  const bool low = std::isfinite(min), high = std::isfinite(max);
  if (low && high) {
    return noun + " in [" + FormatNumberForMessage(min) + ", " + FormatNumberForMessage(max) + "]";
  }
  if (low) return noun + " >= " + FormatNumberForMessage(min);
  if (high) return noun + " <= " + FormatNumberForMessage(max);
  return noun == "a number" ? "a finite number" : noun;
}

std::string IntegerRangeText(int min, int max) {
  return "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
}

// "a number in [0, 1] s" (for "expected ..." messages).
std::string WithUnit(const std::string& text, const std::string& unit) {
  return IsUnitless(unit) ? text : text + " " + unit;
}

// "a number in [0, 1], s" (for the parenthesis of a missing-key message).
std::string WithUnitComma(const std::string& text, const std::string& unit) {
  return IsUnitless(unit) ? text : text + ", " + unit;
}

// A short rendering of a JSON value for "got ..." (non-finite numbers, which only arise in JSON
// built by code, printed as such instead of nlohmann's null).
std::string DescribeValue(const json& value) {
  if (value.is_number_float() && !std::isfinite(value.get<double>())) {
    const double x = value.get<double>();
    return std::isnan(x) ? "NaN (not a finite number)"
                         : std::string(x > 0 ? "inf" : "-inf") + " (not a finite number)";
  }
  std::string text = value.dump();
  constexpr size_t kMaxLength = 60;
  if (text.size() > kMaxLength) text = text.substr(0, kMaxLength - 3) + "...";
  if (value.is_object()) return "an object " + text;
  if (value.is_array()) return "an array " + text;
  return text;
}

std::string Quoted(const std::vector<std::string>& names, const char* quote) {
  std::string out;
  for (const std::string& name : names) {
    out += (out.empty() ? "" : ", ") + std::string(quote) + name + quote;
  }
  return out;
}

// A hint for the hand-edit mistakes behind most parse errors, from the text at the error.
std::string HintFor(const std::string& text, size_t offset, size_t bytes_read) {
  const char c = offset < text.size() ? text[offset] : '\0';
  if (c == '/' || c == '#') return " (JSON has no comments)";
  if (c == '\'') return " (JSON strings take double quotes)";
  if (text.compare(offset, 3, "NaN") == 0 || text.compare(offset, 3, "nan") == 0 ||
      text.compare(offset, 8, "Infinity") == 0 || text.compare(offset, 3, "inf") == 0) {
    return " (JSON has no NaN or Infinity; give a finite number)";
  }
  if (c == '}' || c == ']') {
    const size_t before =
        offset == 0 ? std::string::npos : text.find_last_not_of(" \t\r\n", offset - 1);
    if (before != std::string::npos && text[before] == ',') {
      return " (a comma before the closing bracket?)";
    }
  }
  // The parser ran off the end of the text (in a string, a number or between tokens).
  if (bytes_read >= text.size()) return " (is the file truncated?)";
  return "";
}

}  // namespace

nlohmann::json ParseJsonText(const std::string& text, const std::string& file,
                             const std::vector<std::string>& skimmed_keys) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw InputError(file + ": empty file (expected a JSON object)");
  }
  try {
    CheckedDomBuilder builder(file, skimmed_keys);
    json::sax_parse(text, &builder, json::input_format_t::json, /*strict=*/true,
                    /*ignore_comments=*/false);
    return builder.Take();
  } catch (const json::parse_error& e) {
    // e.byte counts the characters read, the offending one included.
    const size_t offset = e.byte > 0 ? e.byte - 1 : 0;
    std::string detail = ParseErrorDetail(e.what());
    detail += HintFor(text, offset, e.byte);
    throw InputError(Position(file, text, offset) + ": invalid JSON: " + detail);
  } catch (const json::out_of_range& e) {
    // 406 "number overflow parsing '1e999'": a number beyond the range of a double.
    std::string detail = ParseErrorDetail(e.what());
    const size_t open = detail.find('\'');
    const size_t close = detail.rfind('\'');
    if (open != std::string::npos && close > open) {
      const std::string token = detail.substr(open + 1, close - open - 1);
      const size_t at = text.find(token);
      throw InputError((at == std::string::npos ? file : Position(file, text, at)) +
                       ": invalid JSON: the number " + token +
                       " is too large for a double (not a finite number)");
    }
    throw InputError(file + ": invalid JSON: " + detail);
  } catch (const json::exception& e) {
    throw InputError(file + ": invalid JSON: " + ParseErrorDetail(e.what()));
  }
}

nlohmann::json ParseJsonFile(const std::string& path,
                             const std::vector<std::string>& skimmed_keys) {
  return ParseJsonText(ReadInputFile(path), path, skimmed_keys);
}

std::string NearestName(const std::string& name, const std::vector<std::string>& candidates) {
  const std::string lower = Lower(name);
  const int threshold = lower.size() <= 3 ? 1 : lower.size() <= 6 ? 2 : 3;
  std::string best;
  int best_distance = std::numeric_limits<int>::max();
  for (const std::string& candidate : candidates) {
    const std::string other = Lower(candidate);
    int distance = EditDistance(lower, other);
    // A forgotten unit suffix (`mass` for `mass_kg`) or a doubled one is one mistake.
    if (!lower.empty() && (other.rfind(lower + "_", 0) == 0 || lower.rfind(other + "_", 0) == 0)) {
      distance = std::min(distance, 1);
    }
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best_distance <= threshold ? best : "";
}

std::string FormatNumberForMessage(double value) {
  std::string text;
  int digits = 1;
  for (; digits < 12; ++digits) {
    text = fmt::format("{:.{}g}", value, digits);
    if (std::strtod(text.c_str(), nullptr) == value) break;
  }
  // %g switches to an exponent once the exponent reaches the precision (600 -> 6e+02 at one
  // digit); keep plain notation for integers up to 15 digits.
  const int exponent = value == 0.0 || !std::isfinite(value)
                           ? 0
                           : static_cast<int>(std::floor(std::log10(std::abs(value))));
  const int precision = exponent >= digits && exponent < 15 ? exponent + 1 : digits;
  return fmt::format("{:.{}g}", value, precision);
}

JsonObjectReader::JsonObjectReader(const nlohmann::json& value, std::string file,
                                   std::string key_prefix)
    : object_(&value), file_(std::move(file)), key_prefix_(std::move(key_prefix)) {
  if (!value.is_object()) {
    if (key_prefix_.empty()) {
      throw InputError(file_ + ": expected a JSON object at the top level, got " +
                       DescribeValue(value));
    }
    throw InputError(file_ + ": key '" + key_prefix_ + "': expected an object, got " +
                     DescribeValue(value));
  }
}

std::string JsonObjectReader::KeyPath(const std::string& key) const {
  return key_prefix_.empty() ? key : key_prefix_ + "." + key;
}

void JsonObjectReader::Fail(const std::string& key, const std::string& message) const {
  throw InputError(file_ + ": key '" + KeyPath(key) + "': " + message);
}

void JsonObjectReader::FailType(const std::string& key, const std::string& expected,
                                const nlohmann::json& found) const {
  Fail(key, "expected " + expected + ", got " + DescribeValue(found));
}

const nlohmann::json* JsonObjectReader::Find(const std::string& key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.push_back(key);
  const auto it = object_->find(key);
  if (it == object_->end()) return nullptr;
  consumed_.insert(key);
  return &*it;
}

const nlohmann::json& JsonObjectReader::Require(const std::string& key,
                                                const std::string& expected) {
  const json* value = Find(key);
  if (value == nullptr) FailMissing(key, expected);
  return *value;
}

const nlohmann::json& JsonObjectReader::Require(const std::string& key,
                                                const std::function<std::string()>& expected) {
  const json* value = Find(key);
  if (value == nullptr) FailMissing(key, expected());
  return *value;
}

void JsonObjectReader::FailMissing(const std::string& key, const std::string& expected) const {
  // If an unknown key looks like a typo of the missing one, say that instead.
  for (const auto& item : object_->items()) {
    if (std::find(known_.begin(), known_.end(), item.key()) != known_.end()) continue;
    if (!NearestName(item.key(), {key}).empty()) {
      throw InputError(file_ + ": unknown key '" + KeyPath(item.key()) + "' (did you mean '" + key +
                       "'?); '" + KeyPath(key) + "' is required (" + expected + ")");
    }
  }
  throw InputError(file_ + ": missing required key '" + KeyPath(key) + "' (" + expected + ")");
}

// The range texts of the messages below are formatted only for a message: formatting them for
// every key read was a quarter of the instructions of loading a scenario and a controller.
double JsonObjectReader::CheckNumber(const std::string& key, const nlohmann::json& value,
                                     double min, double max, const std::string& unit) const {
  const double x = value.is_number() ? value.get<double>() : 0.0;
  if (!value.is_number() || !std::isfinite(x) || x < min || x > max) {
    FailType(key, WithUnit(RangeText(min, max), unit), value);
  }
  return x;
}

int JsonObjectReader::CheckInteger(const std::string& key, const nlohmann::json& value, int min,
                                   int max, const std::string& unit) const {
  const double x = value.is_number() ? value.get<double>() : 0.0;
  if (!value.is_number() || !std::isfinite(x) || x != std::floor(x) || x < min || x > max) {
    FailType(key, WithUnit(IntegerRangeText(min, max), unit), value);
  }
  return static_cast<int>(x);
}

double JsonObjectReader::Number(const std::string& key, double min, double max,
                                const std::string& unit) {
  const json& value = Require(key, [&] { return WithUnitComma(RangeText(min, max), unit); });
  return CheckNumber(key, value, min, max, unit);
}

double JsonObjectReader::NumberOr(const std::string& key, double default_value, double min,
                                  double max, const std::string& unit) {
  const json* value = Find(key);
  return value == nullptr ? default_value : CheckNumber(key, *value, min, max, unit);
}

int JsonObjectReader::Integer(const std::string& key, int min, int max, const std::string& unit) {
  const json& value = Require(key, [&] { return WithUnitComma(IntegerRangeText(min, max), unit); });
  return CheckInteger(key, value, min, max, unit);
}

int JsonObjectReader::IntegerOr(const std::string& key, int default_value, int min, int max,
                                const std::string& unit) {
  const json* value = Find(key);
  return value == nullptr ? default_value : CheckInteger(key, *value, min, max, unit);
}

std::string JsonObjectReader::String(const std::string& key) {
  const json& value = Require(key, "a string");
  if (!value.is_string()) FailType(key, "a string", value);
  return value.get<std::string>();
}

std::string JsonObjectReader::String(const std::string& key,
                                     const std::vector<std::string>& allowed) {
  const std::string expected = "one of " + Quoted(allowed, "\"");
  const json& value = Require(key, expected);
  if (!value.is_string()) FailType(key, expected, value);
  const std::string text = value.get<std::string>();
  if (std::find(allowed.begin(), allowed.end(), text) == allowed.end()) {
    const std::string nearest = NearestName(text, allowed);
    Fail(key, "expected " + expected + ", got " + DescribeValue(value) +
                  (nearest.empty() ? "" : " (did you mean \"" + nearest + "\"?)"));
  }
  return text;
}

std::string JsonObjectReader::StringOr(const std::string& key, const std::string& default_value) {
  const json* value = Find(key);
  if (value == nullptr) return default_value;
  if (!value->is_string()) FailType(key, "a string", *value);
  return value->get<std::string>();
}

bool JsonObjectReader::Bool(const std::string& key) {
  const json& value = Require(key, "true or false");
  if (!value.is_boolean()) FailType(key, "true or false", value);
  return value.get<bool>();
}

bool JsonObjectReader::BoolOr(const std::string& key, bool default_value) {
  const json* value = Find(key);
  if (value == nullptr) return default_value;
  if (!value->is_boolean()) FailType(key, "true or false", *value);
  return value->get<bool>();
}

JsonObjectReader JsonObjectReader::Object(const std::string& key) {
  const json& value = Require(key, "an object");
  if (!value.is_object()) FailType(key, "an object", value);
  return JsonObjectReader(value, file_, KeyPath(key));
}

std::vector<JsonObjectReader> JsonObjectReader::ObjectArray(const std::string& key,
                                                            size_t min_size) {
  const json& value = Require(key, "an array of objects");
  if (!value.is_array()) FailType(key, "an array of objects", value);
  if (value.size() < min_size) {
    Fail(key, "expected an array of at least " + std::to_string(min_size) + " object" +
                  (min_size == 1 ? "" : "s") + ", got " + std::to_string(value.size()));
  }
  std::vector<JsonObjectReader> out;
  out.reserve(value.size());
  for (size_t i = 0; i < value.size(); ++i) {
    out.emplace_back(value[i], file_, KeyPath(key) + "[" + std::to_string(i) + "]");
  }
  return out;
}

std::vector<double> JsonObjectReader::NumberArray(const std::string& key, double min, double max,
                                                  const std::string& unit, size_t min_size) {
  const auto expected = [&] { return RangeText(min, max, "an array of numbers"); };
  const json& value = Require(key, [&] { return WithUnitComma(expected(), unit); });
  if (!value.is_array()) FailType(key, WithUnit(expected(), unit), value);
  if (value.size() < min_size) {
    Fail(key, "expected an array of at least " + std::to_string(min_size) + " number" +
                  (min_size == 1 ? "" : "s") + ", got " + std::to_string(value.size()));
  }
  std::vector<double> out;
  out.reserve(value.size());
  for (size_t i = 0; i < value.size(); ++i) {
    out.push_back(CheckNumber(key + "[" + std::to_string(i) + "]", value[i], min, max, unit));
  }
  return out;
}

bool JsonObjectReader::Has(const std::string& key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.push_back(key);
  return object_->contains(key);
}

const nlohmann::json& JsonObjectReader::Get(const std::string& key) {
  return Require(key, "a value");
}

std::vector<std::string> JsonObjectReader::Keys() const {
  std::vector<std::string> keys;
  for (const auto& item : object_->items()) keys.push_back(item.key());
  return keys;
}

void JsonObjectReader::Finish() const {
  std::vector<std::string> unknown;
  for (const auto& item : object_->items()) {
    if (consumed_.count(item.key()) == 0) unknown.push_back(item.key());
  }
  if (unknown.empty()) return;
  // Suggest among the valid keys the file does not use first: the typo presumably stands for one.
  std::vector<std::string> unused;
  for (const std::string& key : known_) {
    if (!object_->contains(key)) unused.push_back(key);
  }
  std::string nearest = NearestName(unknown.front(), unused);
  if (nearest.empty()) nearest = NearestName(unknown.front(), known_);
  std::string message = file_ + ": unknown key '" + KeyPath(unknown.front()) + "'";
  if (!nearest.empty()) {
    message += " (did you mean '" + nearest + "'?)";
  } else if (known_.empty()) {
    message += " (this object takes no keys)";
  } else {
    message += " (valid keys here: " + Quoted(known_, "") + ")";
  }
  if (unknown.size() > 1) {
    std::vector<std::string> others(unknown.begin() + 1, unknown.end());
    for (std::string& other : others) other = "'" + KeyPath(other) + "'";
    message += "; also unknown: " + Quoted(others, "");
  }
  throw InputError(message);
}

}  // namespace yawlab
