// Reading a trace for the fit: columns, checks with the file and line, the noise estimate.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "model/io/json_reader.h"
#include "model/units.h"
#include "tuning/fit.h"
#include "tuning/fit_internal.h"

namespace yawlab {
namespace fit_internal {

std::string Format(double value, int digits) {
  return std::isfinite(value) ? fmt::format("{:.{}g}", value, digits) : "n/a";
}

std::vector<std::string> ChannelColumns() {
  std::vector<std::string> out;
  for (const ChannelSpec& c : kChannels) out.push_back(c.column);
  return out;
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// " (did you mean 'X'?)" for the nearest candidate, or "". A name with a typo and without its
// unit suffix (`cornering_stifness`) is matched against the candidates cut to its length.
std::string Suggest(const std::string& name, const std::vector<std::string>& candidates) {
  std::string nearest = NearestName(name, candidates);
  if (nearest.empty() && name.size() >= 4) {
    std::vector<std::string> heads;
    for (const std::string& c : candidates) heads.push_back(c.substr(0, name.size()));
    const std::string head = NearestName(name, heads);
    if (!head.empty())
      nearest = candidates[std::find(heads.begin(), heads.end(), head) - heads.begin()];
  }
  return nearest.empty() ? "" : " (did you mean '" + nearest + "'?)";
}

std::string FileStem(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = name.rfind('.');
  return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

}  // namespace fit_internal

using namespace fit_internal;  // NOLINT: this file's own helpers

const char* FitChannelColumn(FitChannel channel) {
  return kChannels[static_cast<int>(channel)].column;
}
const char* FitChannelUnit(FitChannel channel) { return kChannels[static_cast<int>(channel)].unit; }

std::vector<std::string> FitColumnNames() {
  std::vector<std::string> names = {"t_s", "delta_rw_rad", "steer_sw_deg", "mu", "vy_mps"};
  for (const char* b : kBrakeColumns) names.push_back(b);
  for (const ChannelSpec& c : kChannels) names.push_back(c.column);
  return names;
}

FitTrace FitTraceFromTable(const CsvTable& table) {
  FitTrace f;
  f.file = table.file;
  if (table.rows.size() < 3) {
    throw InputError(table.file + ": the fit needs at least 3 rows, the trace has " +
                     std::to_string(table.rows.size()));
  }
  const auto has = [&](const char* name) { return table.ColumnIndex(name) >= 0; };
  const auto raw = [&](const char* name) {
    std::vector<double> v;
    const int j = table.ColumnIndex(name);
    for (const std::vector<double>& row : table.rows) v.push_back(row[j]);
    return v;
  };
  f.t_s = table.Column("t_s");
  for (size_t k = 0; k + 1 < f.t_s.size(); ++k) {
    if (!(f.t_s[k + 1] > f.t_s[k])) {
      throw InputError(table.file + ":" + std::to_string(CsvTable::LineOfRow(k + 1)) +
                       ": column 't_s': time does not increase");
    }
  }
  if (has("delta_rw_rad")) {
    f.steer = table.Column("delta_rw_rad");
    f.steer_is_road_wheel = true;
  } else if (has("steer_sw_deg")) {
    f.steer = table.Column("steer_sw_deg");
  } else {
    throw InputError(table.file +
                     ": no steering column: the fit needs 'delta_rw_rad' (road-wheel angle) or "
                     "'steer_sw_deg' (steering-wheel angle); use --map LOG_NAME=steer_sw_deg for "
                     "a log that names it differently");
  }
  if (has("vx_mps")) f.vx_mps = raw("vx_mps");
  if (has("vy_mps")) f.vy_mps = raw("vy_mps");
  if (!has("vx_mps") && !has(kBrakeColumns[0])) {
    throw InputError(table.file +
                     ": no speed input: the fit needs 'vx_mps' (prescribed speed) or " +
                     "the four brake_*_Nm columns (torques as inputs)");
  }
  int brakes = 0;
  for (const char* b : kBrakeColumns) brakes += has(b) ? 1 : 0;
  if (brakes != 0 && brakes != kNumWheels) {
    std::string missing;
    for (const char* b : kBrakeColumns) {
      if (!has(b)) missing += (missing.empty() ? "" : ", ") + std::string(b);
    }
    throw InputError(table.file + ": brake torques need all four columns; missing " + missing);
  }
  if (brakes == kNumWheels) {
    for (int i = 0; i < kNumWheels; ++i) {
      f.brake_Nm[i] = table.Column(kBrakeColumns[i]);
      for (size_t k = 0; k < f.brake_Nm[i].size(); ++k) {
        if (f.brake_Nm[i][k] < 0) {
          throw InputError(table.file + ":" + std::to_string(CsvTable::LineOfRow(k)) +
                           ": column '" + kBrakeColumns[i] +
                           "': a brake torque is a magnitude (>= 0), got " +
                           Format(f.brake_Nm[i][k]));
        }
      }
    }
  }
  if (has("mu")) {
    f.mu = table.Column("mu");
    for (size_t k = 0; k < f.mu.size(); ++k) {
      if (f.mu[k] < kFrictionMin || f.mu[k] > kFrictionMax) {
        throw InputError(table.file + ":" + std::to_string(CsvTable::LineOfRow(k)) +
                         ": column 'mu': expected a friction coefficient in [0.05, 1.5], got " +
                         Format(f.mu[k]));
      }
    }
  }
  bool any = false;
  for (int c = 0; c < kNumFitChannels; ++c) {
    if (!has(kChannels[c].column)) continue;
    f.measured[c] = raw(kChannels[c].column);
    bool valid = false;
    for (double v : f.measured[c]) valid = valid || std::isfinite(v);
    if (!valid) f.measured[c].clear();
    any = any || (valid && ChannelAt(c) != FitChannel::kVx && ChannelAt(c) != FitChannel::kAx);
  }
  if (!any && !(f.HasBrakes() && (f.Has(FitChannel::kVx) || f.Has(FitChannel::kAx)))) {
    throw InputError(table.file + ": no measured output: the fit compares " +
                     JoinNames(ChannelColumns()) + " (columns: " + JoinNames(table.columns) + ")");
  }
  return f;
}

namespace {

// A --map source: "-Name[unit]" -> name "Name", unit "unit", sign -1.
struct MapSource {
  std::string name;
  std::string unit;  // "" = ours
  double sign = 1.0;
};

MapSource ParseMapSource(const std::string& spec, const std::string& to) {
  MapSource s;
  std::string rest = spec;
  if (!rest.empty() && rest[0] == '-') {
    s.sign = -1.0;
    rest = rest.substr(1);
  }
  const size_t open = rest.find('[');
  if (open != std::string::npos) {
    if (rest.back() != ']' || open == 0) {
      throw InputError("--map " + spec + "=" + to +
                       ": expected LOG_NAME[UNIT]=OURS, e.g. Speed[km/h]=vx_mps");
    }
    s.unit = rest.substr(open + 1, rest.size() - open - 2);
    rest = rest.substr(0, open);
  }
  if (rest.empty()) throw InputError("--map " + spec + "=" + to + ": no log column name");
  s.name = rest;
  return s;
}

}  // namespace

double MapUnitFactor(const std::string& target, const std::string& unit) {
  struct Unit {
    const char* suffix;  // of our column name
    const char* unit;
    double factor;
  };
  static const Unit kUnits[] = {{"_mps2", "m/s^2", 1.0},     {"_mps2", "m/s2", 1.0},
                                {"_mps2", "g", 9.80665},     {"_mps", "m/s", 1.0},
                                {"_mps", "km/h", 1.0 / 3.6}, {"_mps", "mph", 0.44704},
                                {"_radps", "rad/s", 1.0},    {"_radps", "deg/s", kPi / 180.0},
                                {"_rad", "rad", 1.0},        {"_rad", "deg", kPi / 180.0},
                                {"_deg", "deg", 1.0},        {"_deg", "rad", 180.0 / kPi},
                                {"_Nm", "N*m", 1.0},         {"_Nm", "Nm", 1.0},
                                {"_Nm", "kN*m", 1000.0},     {"_s", "s", 1.0},
                                {"_s", "ms", 0.001},         {"mu", "1", 1.0}};
  const auto ends_with = [&](const char* suffix) {
    const std::string s = suffix;
    return target.size() >= s.size() && target.compare(target.size() - s.size(), s.size(), s) == 0;
  };
  std::string allowed;
  const char* matched = nullptr;
  for (const Unit& u : kUnits) {
    if (matched == nullptr && ends_with(u.suffix)) matched = u.suffix;
    if (matched == nullptr || std::string(u.suffix) != matched) continue;
    if (unit == u.unit) return u.factor;
    allowed += (allowed.empty() ? "" : ", ") + std::string(u.unit);
  }
  throw InputError("--map ...[" + unit + "]=" + target + ": '" + unit + "' is not a unit of " +
                   target + (allowed.empty() ? "" : "; it takes " + allowed));
}

FitTrace LoadFitTrace(const std::string& path,
                      const std::map<std::string, std::string>& column_map) {
  const std::vector<std::string> ours = FitColumnNames();
  std::string time_column = "t_s";
  std::vector<std::pair<MapSource, std::string>> map;
  for (const auto& [spec, to] : column_map) {
    if (std::find(ours.begin(), ours.end(), to) == ours.end()) {
      throw InputError("--map " + spec + "=" + to + ": '" + to + "' is not a column the fit reads" +
                       Suggest(to, ours) + "; it reads " + JoinNames(ours));
    }
    MapSource source = ParseMapSource(spec, to);
    if (!source.unit.empty()) MapUnitFactor(to, source.unit);  // a bad unit fails before reading
    if (to == "t_s") {
      if (source.sign < 0) throw InputError("--map " + spec + "=t_s: time cannot change sign");
      time_column = source.name;
    }
    map.emplace_back(source, to);
  }
  CsvTable table = ReadCsv(path, time_column);
  for (const auto& [source, to] : map) {
    const std::string& from = source.name;
    const int j = table.ColumnIndex(from);
    if (j < 0) {
      throw InputError(path + ": --map " + from + "=" + to + ": the file has no column '" + from +
                       "'" + Suggest(from, table.columns) +
                       " (columns: " + JoinNames(table.columns) + ")");
    }
    const int clash = table.ColumnIndex(to);
    if (clash >= 0 && clash != j) {
      throw InputError(path + ": --map " + from + "=" + to + ": the file already has a column '" +
                       to + "'");
    }
    table.columns[j] = to;
    const double factor =
        source.sign * (source.unit.empty() ? 1.0 : MapUnitFactor(to, source.unit));
    if (factor != 1.0) {
      for (std::vector<double>& row : table.rows) row[j] *= factor;
    }
  }
  return FitTraceFromTable(table);
}

double EstimateNoiseSigma(const std::vector<double>& samples) {
  std::vector<double> d3;
  for (size_t k = 3; k < samples.size(); ++k) {
    const double a = samples[k - 3], b = samples[k - 2], c = samples[k - 1], d = samples[k];
    if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c) || !std::isfinite(d)) continue;
    d3.push_back(std::abs(d - 3.0 * c + 3.0 * b - a));
  }
  if (d3.size() < 5) return 0.0;
  const size_t mid = d3.size() / 2;
  std::nth_element(d3.begin(), d3.begin() + mid, d3.end());
  double median = d3[mid];
  if (d3.size() % 2 == 0) {
    median = 0.5 * (median + *std::max_element(d3.begin(), d3.begin() + mid));
  }
  return 1.482602218505602 * median / std::sqrt(20.0);
}

}  // namespace yawlab
