#include "validation/iso3888.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include "model/io/csv.h"
#include "model/io/table.h"
#include "model/units.h"
#include "validation/report_cells.h"
#include "validation/signal.h"
#include "validation/smoothest_line.h"

namespace yawlab {
namespace {
constexpr double kMaxConeSpacing_m = 3.0;
constexpr double kPathSpacing_m = 0.25;

TrackSection Gated(int number, double start_x_m, double length_m, double left_y_m,
                   double right_y_m) {
  TrackSection s;
  s.number = number;
  s.start_x_m = start_x_m;
  s.length_m = length_m;
  s.gated = true;
  s.left_y_m = left_y_m;
  s.right_y_m = right_y_m;
  return s;
}

TrackSection Free(int number, double start_x_m, double length_m) {
  TrackSection s;
  s.number = number;
  s.start_x_m = start_x_m;
  s.length_m = length_m;
  return s;
}

// The gated section whose x range contains x (first match), or nullptr.
const TrackSection* GatedSectionAt(const Track& track, double x_m) {
  for (const TrackSection& s : track.sections) {
    if (s.gated && x_m >= s.start_x_m && x_m <= s.end_x_m()) return &s;
  }
  return nullptr;
}

}  // namespace

const char* Iso3888PartName(Iso3888Part part) {
  return part == Iso3888Part::kDoubleLaneChange ? "ISO 3888-1 double lane change"
                                                : "ISO 3888-2 obstacle avoidance";
}

Track MakeIso3888Track(Iso3888Part part, double vehicle_width_m, double start_x_m,
                       LaneOffsetConvention convention) {
  Track t;
  t.part = part;
  t.vehicle_width_m = vehicle_width_m;
  t.convention = convention;
  t.start_x_m = start_x_m;
  const double w = vehicle_width_m;
  double x = start_x_m;
  const auto add = [&](const TrackSection& s) {
    t.sections.push_back(s);
    x += s.length_m;
  };
  if (part == Iso3888Part::kDoubleLaneChange) {
    t.name = "iso3888_1";
    const double w1 = 1.1 * w + 0.25, w3 = 1.2 * w + 0.25, w5 = 1.3 * w + 0.25;
    const double offset_m = 3.5;
    double right3, right5;
    if (convention == LaneOffsetConvention::kRightBoundaries) {
      right3 = 0.5 * w1 - offset_m;
      right5 = 0.5 * w1;
    } else {
      right3 = -offset_m + 0.5 * w3;
      right5 = 0.5 * w5;
    }
    add(Gated(1, x, 15.0, -0.5 * w1, 0.5 * w1));
    add(Free(2, x, 30.0));
    add(Gated(3, x, 25.0, right3 - w3, right3));
    add(Free(4, x, 25.0));
    add(Gated(5, x, 15.0, right5 - w5, right5));
    add(Gated(6, x, 15.0, right5 - w5, right5));
  } else {
    t.name = "iso3888_2";
    const double w1 = 1.1 * w + 0.25, w3 = w + 1.0, w5 = std::max(1.3 * w + 0.25, 3.0);
    const double right3 = -0.5 * w1 - 1.0;
    add(Gated(1, x, 12.0, -0.5 * w1, 0.5 * w1));
    add(Free(2, x, 13.5));
    add(Gated(3, x, 11.0, right3 - w3, right3));
    add(Free(4, x, 12.5));
    add(Gated(5, x, 12.0, 0.5 * w1 - w5, 0.5 * w1));
  }
  for (const TrackSection& s : t.sections) {
    if (!s.gated) continue;
    const int intervals = static_cast<int>(std::ceil(s.length_m / kMaxConeSpacing_m - 1e-9));
    const double spacing = s.length_m / intervals;
    for (int side = 0; side < 2; ++side) {
      for (int k = 0; k <= intervals; ++k) {
        Cone c;
        c.x_m = s.start_x_m + k * spacing;
        c.left = side == 0;
        c.y_m = c.left ? s.left_y_m : s.right_y_m;
        c.section = s.number;
        c.from_x_m = std::max(s.start_x_m, c.x_m - 0.5 * spacing);
        c.to_x_m = std::min(s.end_x_m(), c.x_m + 0.5 * spacing);
        t.cones.push_back(c);
      }
    }
  }
  return t;
}

namespace {

struct Knot {
  double x_m, y_m;
};

// The knots of the driver's line (see DriverLine in the header).
std::vector<Knot> LineKnots(const Track& track, const DriverLine& line) {
  struct Lane {
    double start_x_m, end_x_m, centre_y_m, slack_m;
  };
  std::vector<Lane> lanes;
  for (const TrackSection& s : track.sections) {
    if (!s.gated) continue;
    const double slack = std::max(0.0, 0.5 * (s.width_m() - track.vehicle_width_m));
    if (!lanes.empty() && lanes.back().end_x_m == s.start_x_m &&
        lanes.back().centre_y_m == s.centre_y_m() && lanes.back().slack_m == slack) {
      lanes.back().end_x_m = s.end_x_m();  // one lane over consecutive sections
      continue;
    }
    lanes.push_back({s.start_x_m, s.end_x_m(), s.centre_y_m(), slack});
  }
  std::vector<Knot> knots;
  const auto toward = [](double from, double to) {
    return to > from ? 1.0 : to < from ? -1.0 : 0.0;
  };
  for (size_t i = 0; i < lanes.size(); ++i) {
    const Lane& l = lanes[i];
    const double shift = line.lane_use * l.slack_m;
    const bool first = i == 0, last = i + 1 == lanes.size();
    const double y_in =
        l.centre_y_m + (first ? 0.0 : shift * toward(l.centre_y_m, lanes[i - 1].centre_y_m));
    const double y_out =
        l.centre_y_m + (last ? 0.0 : shift * toward(l.centre_y_m, lanes[i + 1].centre_y_m));
    const double ext = line.transition_extension_m;
    double x_in = l.start_x_m + (first ? 0.0 : ext);
    double x_out = l.end_x_m - (last ? 0.0 : ext);
    if (x_out < x_in) x_in = x_out = 0.5 * (l.start_x_m + l.end_x_m);
    knots.push_back({x_in, y_in});
    knots.push_back({x_out, y_out});
  }
  return knots;
}

}  // namespace

double Track::LineY(double x_m, const DriverLine& line) const {
  const std::vector<Knot> knots = LineKnots(*this, line);
  if (knots.empty()) return 0.0;
  if (x_m <= knots.front().x_m) return knots.front().y_m;
  for (size_t i = 1; i < knots.size(); ++i) {
    if (x_m > knots[i].x_m) continue;
    const Knot& a = knots[i - 1];
    const Knot& b = knots[i];
    if (!(b.x_m > a.x_m)) return b.y_m;
    const double u = (x_m - a.x_m) / (b.x_m - a.x_m);
    return a.y_m + (b.y_m - a.y_m) * 0.5 * (1.0 - std::cos(kPi * u));
  }
  return knots.back().y_m;
}

Path Track::DriverPath(const DriverLine& line, double exit_m) const {
  std::vector<double> x, y;
  const double end = end_x_m() + exit_m;
  const int n = static_cast<int>(std::ceil(end / kPathSpacing_m));
  for (int i = 0; i <= n; ++i) {
    const double xi = i * kPathSpacing_m;
    x.push_back(xi);
    y.push_back(LineY(xi, line));
  }
  return Path(std::move(x), std::move(y));
}

Path SmoothestDriverPath(const Track& track, const VehicleParamsd& vehicle,
                         const BodyGeometry& body, const DriverLine& line, double exit_m) {
  LineBody b;
  b.front_m = vehicle.cg_to_front_axle_m + body.front_overhang_m;
  b.rear_m = vehicle.cg_to_rear_axle_m + body.rear_overhang_m;
  b.half_width_m = 0.5 * body.width_m;
  b.clearance_m = line.clearance_m;
  std::vector<Gate> gates;
  for (const TrackSection& s : track.sections) {
    if (s.gated) gates.push_back({s.start_x_m, s.end_x_m(), s.left_y_m, s.right_y_m});
  }
  // The line depends on the course and the body only: solved once for each (every speed of a
  // search, every evaluation of a tune drives the same one).
  std::vector<double> key = {b.front_m, b.rear_m, b.half_width_m, b.clearance_m, exit_m};
  for (const Gate& g : gates)
    key.insert(key.end(), {g.start_x_m, g.end_x_m, g.left_y_m, g.right_y_m});
  static std::mutex mutex;
  static std::map<std::vector<double>, Path> cache;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }
  const SmoothestLine solved = SolveSmoothestLine(gates, b);
  // Straight at y = 0 from x = 0 to the grid, the grid, straight on beyond it.
  std::vector<double> x, y;
  for (double xi = 0.0; xi < solved.x_m.front() - 1e-9; xi += kPathSpacing_m) {
    x.push_back(xi);
    y.push_back(0.0);
  }
  x.insert(x.end(), solved.x_m.begin(), solved.x_m.end());
  y.insert(y.end(), solved.y_m.begin(), solved.y_m.end());
  const double end = track.end_x_m() + exit_m;
  for (double xi = solved.x_m.back() + kPathSpacing_m; xi <= end + kPathSpacing_m;
       xi += kPathSpacing_m) {
    x.push_back(xi);
    y.push_back(solved.y_m.back());
  }
  Path path(std::move(x), std::move(y));
  const std::lock_guard<std::mutex> lock(mutex);
  return cache.emplace(std::move(key), std::move(path)).first->second;
}

BodyGeometry DefaultBody(const VehicleParamsd& vehicle) {
  BodyGeometry b;
  b.width_m = vehicle.track_width_m + 0.30;
  return b;
}

std::array<std::array<double, 2>, 4> BodyCorners(double x_m, double y_m, double psi_rad,
                                                 const VehicleParamsd& vehicle,
                                                 const BodyGeometry& body) {
  const double front = vehicle.cg_to_front_axle_m + body.front_overhang_m;
  const double rear = -(vehicle.cg_to_rear_axle_m + body.rear_overhang_m);
  const double half = 0.5 * body.width_m;
  const double local[4][2] = {{front, -half}, {front, half}, {rear, -half}, {rear, half}};
  const double c = std::cos(psi_rad), s = std::sin(psi_rad);
  std::array<std::array<double, 2>, 4> out;
  for (int i = 0; i < 4; ++i) {
    out[i] = {x_m + c * local[i][0] - s * local[i][1], y_m + s * local[i][0] + c * local[i][1]};
  }
  return out;
}

ConeCheck CheckCones(const Track& track, const std::vector<TraceRow>& trace,
                     const VehicleParamsd& vehicle, const BodyGeometry& body) {
  ConeCheck check;
  std::vector<bool> hit(track.cones.size(), false);
  for (const TraceRow& row : trace) {
    const auto corners = BodyCorners(row.x_m, row.y_m, row.psi_rad, vehicle, body);
    double rear_x = INFINITY;
    for (const auto& corner : corners) {
      rear_x = std::min(rear_x, corner[0]);
      const TrackSection* s = GatedSectionAt(track, corner[0]);
      if (s == nullptr) continue;
      for (int side = 0; side < 2; ++side) {
        const bool left = side == 0;
        const double excess = left ? s->left_y_m - corner[1] : corner[1] - s->right_y_m;
        check.min_clearance_m = std::min(check.min_clearance_m, -excess);
        if (excess <= 0.0) continue;
        check.max_excess_m = std::max(check.max_excess_m, excess);
        for (size_t k = 0; k < track.cones.size(); ++k) {
          const Cone& cone = track.cones[k];
          if (cone.section != s->number || cone.left != left) continue;
          if (corner[0] < cone.from_x_m || corner[0] > cone.to_x_m) continue;
          if (!hit[k] && !std::isfinite(check.first_hit_x_m)) check.first_hit_x_m = corner[0];
          hit[k] = true;
          break;
        }
      }
    }
    if (rear_x > track.end_x_m() && !check.reached_end) {
      check.reached_end = true;
      check.reached_end_t_s = row.t_s;
    }
  }
  for (size_t k = 0; k < hit.size(); ++k) {
    if (hit[k]) check.hit_cones.push_back(static_cast<int>(k));
  }
  check.cones_hit = static_cast<int>(check.hit_cones.size());
  return check;
}

const char* LaneChangeDriverName(LaneChangeDriver driver) {
  return driver == LaneChangeDriver::kLqPreview ? "lq_preview" : "preview";
}

bool ParseLaneChangeDriver(const std::string& name, LaneChangeDriver* driver) {
  for (LaneChangeDriver d : {LaneChangeDriver::kPreview, LaneChangeDriver::kLqPreview}) {
    if (name == LaneChangeDriverName(d)) {
      *driver = d;
      return true;
    }
  }
  return false;
}

void LaneChangeConfig::UseDriver(LaneChangeDriver d) {
  driver_kind = d;
  line.smoothest = d == LaneChangeDriver::kLqPreview;
}

Scenario LaneChangeScenario(const Scenario& base, const Track& track, double speed_kmh,
                            const LaneChangeConfig& config) {
  Scenario s = base;
  s.name = fmt::format("{}_{:.0f}kmh", track.name, speed_kmh);
  s.description = Iso3888PartName(track.part);
  s.initial_speed_mps = speed_kmh / 3.6;
  s.steering = SteeringProfile();  // the driver steers
  const double distance_m = track.end_x_m() + 0.5 * config.exit_m;
  s.duration_s = distance_m / (0.75 * s.initial_speed_mps) + 1.0;
  s.log_dt_s = config.log_dt_s;
  s.score_from_s = std::min(1.0, 0.5 * s.duration_s);
  s.drive_torque_Nm = 0.0;
  return s;
}

LaneChangeRun RunLaneChange(const Scenario& base, const ControllerSpec& spec, Iso3888Part part,
                            double speed_kmh, const LaneChangeConfig& config, bool keep_trace) {
  const VehicleParamsd plant = base.Plant();
  const BodyGeometry body = DefaultBody(plant);
  const Track track = MakeIso3888Track(part, body.width_m, config.run_up_m, config.convention);
  const Scenario s = LaneChangeScenario(base, track, speed_kmh, config);
  Path path = config.line.smoothest
                  ? SmoothestDriverPath(track, plant, body, config.line, config.exit_m)
                  : track.DriverPath(config.line, config.exit_m);
  const double coast_from_x_m = part == Iso3888Part::kObstacleAvoidance ? track.start_x_m : 1e30;
  std::unique_ptr<Driver> driver;
  if (config.driver_kind == LaneChangeDriver::kLqPreview) {
    LqPreviewDriverConfig driver_config = config.lq_driver;
    driver_config.hold_speed = true;
    driver_config.coast_from_x_m = coast_from_x_m;
    driver = std::make_unique<LqPreviewDriver>(std::move(path), driver_config);
  } else {
    PreviewDriverConfig driver_config = config.driver;
    driver_config.hold_speed = true;
    driver_config.coast_from_x_m = coast_from_x_m;
    driver = std::make_unique<PreviewDriver>(std::move(path), driver_config);
  }
  SimulationOptions options;
  options.actuator_limits = spec.limits;
  options.driver = driver.get();
  const std::unique_ptr<Controller> controller = MakeController(spec);
  SimulationResult r = Simulate(s, controller.get(), options);

  LaneChangeRun run;
  run.entry_speed_kmh = speed_kmh;
  run.status = r.status;
  run.message = r.message;
  run.cones = CheckCones(track, r.trace, plant, body);
  std::vector<double> x, vx;
  for (const TraceRow& row : r.trace) {
    if (!x.empty() && row.x_m <= x.back()) break;  // x is increasing while the car goes ahead
    x.push_back(row.x_m);
    vx.push_back(row.vx_mps * 3.6);
  }
  run.measured_entry_speed_kmh = InterpolateAt(x, vx, track.start_x_m);
  run.exit_speed_kmh = InterpolateAt(x, vx, track.end_x_m());
  for (const TraceRow& row : r.trace) {
    run.peak_abs_beta_deg = std::max(run.peak_abs_beta_deg, std::abs(row.beta_rad) * kRadToDeg);
    run.peak_abs_ay_mps2 = std::max(run.peak_abs_ay_mps2, std::abs(row.ay_mps2));
    run.max_abs_steer_sw_deg = std::max(run.max_abs_steer_sw_deg, std::abs(row.steer_sw_deg));
  }
  // The metrics time the spin at every plant step; a spin after the body passed the end is not
  // one "before the end" (NaN end time: it never passed, so any spin counts).
  run.spun_before_end = r.metrics.spun && !(r.metrics.spin_time_s > run.cones.reached_end_t_s);
  run.passed = LaneChangePassed(r.status, run.cones, run.spun_before_end);
  if (keep_trace) run.trace = std::move(r.trace);
  return run;
}

bool LaneChangePassed(RunStatus status, const ConeCheck& cones, bool spun_before_end) {
  return status != RunStatus::kDiverged && cones.cones_hit == 0 && cones.reached_end &&
         !spun_before_end;
}

SpeedSearch SearchSpeeds(const LaneChangeConfig& config,
                         const std::function<LaneChangeRun(double speed_kmh)>& run) {
  SpeedSearch search;
  const double eps = 1e-9;
  const double lo = config.min_speed_kmh, hi = config.max_speed_kmh;
  const double coarse = config.coarse_step_kmh > 0.0 ? config.coarse_step_kmh : hi - lo;
  const double fine = config.resolution_kmh > 0.0 ? config.resolution_kmh : coarse;
  // The highest pass so far and the lowest failure above it keep their traces. The grid is
  // ascending and the refinement lies between the highest passing grid speed and the failing grid
  // speed after it, so these two are never lost; a fallback re-runs one if it were.
  bool have_best = false, have_fail = false;
  const auto add = [&](double speed_kmh) {
    LaneChangeRun r = run(speed_kmh);
    LaneChangeRun copy = r;
    copy.trace.clear();
    copy.trace.shrink_to_fit();
    search.runs.push_back(std::move(copy));
    if (r.passed) {
      if (!have_best || speed_kmh > search.best.entry_speed_kmh) {
        search.best = std::move(r);
        have_best = true;
        if (have_fail && search.first_fail.entry_speed_kmh < speed_kmh) {
          have_fail = false;
          search.first_fail = LaneChangeRun();
        }
      }
    } else if ((!have_best || speed_kmh > search.best.entry_speed_kmh) &&
               (!have_fail || speed_kmh < search.first_fail.entry_speed_kmh)) {
      search.first_fail = std::move(r);
      have_fail = true;
    }
    return search.runs.back().passed;
  };
  std::vector<double> grid;
  for (int k = 0;; ++k) {
    const double v = lo + k * coarse;
    if (v > hi - eps) break;
    grid.push_back(v);
  }
  grid.push_back(hi);
  double highest_grid_pass = NAN;
  for (double v : grid) {
    if (add(v)) highest_grid_pass = v;
  }
  if (std::isfinite(highest_grid_pass) && highest_grid_pass < hi - eps) {
    const double next = *std::upper_bound(grid.begin(), grid.end(), highest_grid_pass + eps);
    for (int k = 1;; ++k) {
      const double v = highest_grid_pass + k * fine;
      if (v > next - eps) break;
      add(v);
    }
  }
  for (const LaneChangeRun& r : search.runs) {
    if (r.passed && !(r.entry_speed_kmh <= search.highest_passed_kmh)) {
      search.highest_passed_kmh = r.entry_speed_kmh;
    }
    if (r.passed && std::abs(r.entry_speed_kmh - hi) < eps) search.passed_at_max = true;
  }
  // The lowest failure above the answer (or the lowest failure): re-run it for its trace if the
  // bookkeeping above did not keep it.
  double lowest_fail = NAN;
  for (const LaneChangeRun& r : search.runs) {
    if (r.passed || r.entry_speed_kmh <= search.highest_passed_kmh) continue;
    if (!(r.entry_speed_kmh >= lowest_fail)) lowest_fail = r.entry_speed_kmh;
  }
  if (std::isfinite(lowest_fail) &&
      (!have_fail || search.first_fail.entry_speed_kmh != lowest_fail)) {
    search.first_fail = run(lowest_fail);
  } else if (!std::isfinite(lowest_fail)) {
    search.first_fail = LaneChangeRun();
  }
  return search;
}

SpeedSearch SearchHighestPassedSpeed(const Scenario& base, const ControllerSpec& spec,
                                     Iso3888Part part, const LaneChangeConfig& config) {
  SpeedSearch search = SearchSpeeds(config, [&](double speed_kmh) {
    return RunLaneChange(base, spec, part, speed_kmh, config, true);
  });
  search.part = part;
  search.mu = base.friction.Nominal(0.0, 0.0);
  return search;
}

std::string TrackMarkdown(const Track& track) {
  std::string out = fmt::format("{}, vehicle width W = {:.3f} m, lane offset convention: {}\n\n",
                                Iso3888PartName(track.part), track.vehicle_width_m,
                                track.convention == LaneOffsetConvention::kRightBoundaries
                                    ? "right-hand boundaries"
                                    : "centrelines");
  std::vector<TableColumn> columns;
  for (const char* title : {"section", "x from (m)", "x to (m)", "length (m)", "lane width (m)",
                            "left boundary y (m)", "right boundary y (m)", "centre y (m)"}) {
    columns.push_back({title, Align::kRight});
  }
  Table sections(columns);
  for (const TrackSection& s : track.sections) {
    sections.Row(
        {std::to_string(s.number), FixedOrDash(s.start_x_m, 2), FixedOrDash(s.end_x_m(), 2),
         FixedOrDash(s.length_m, 2), s.gated ? FixedOrDash(s.width_m(), 3) : "(free)",
         s.gated ? FixedOrDash(s.left_y_m, 3) : "", s.gated ? FixedOrDash(s.right_y_m, 3) : "",
         s.gated ? FixedOrDash(s.centre_y_m(), 3) : ""});
  }
  out += sections.Markdown();
  out += "\n(y is SAE ground y, positive to the right; the lane change goes to the left.)\n";
  return out;
}

std::string TrackConesCsv(const Track& track) {
  std::string out = "x_m,y_m,section,left\n";
  for (const Cone& c : track.cones) {
    out += FormatCsvNumber(c.x_m) + "," + FormatCsvNumber(c.y_m) + "," + std::to_string(c.section) +
           "," + (c.left ? "1" : "0") + "\n";
  }
  return out;
}

std::string BodyPathCsv(const std::vector<TraceRow>& trace, const VehicleParamsd& vehicle,
                        const BodyGeometry& body) {
  std::string out = "t_s,x_m,y_m,fl_x_m,fl_y_m,fr_x_m,fr_y_m,rl_x_m,rl_y_m,rr_x_m,rr_y_m\n";
  for (const TraceRow& row : trace) {
    out +=
        FormatCsvNumber(row.t_s) + "," + FormatCsvNumber(row.x_m) + "," + FormatCsvNumber(row.y_m);
    for (const auto& c : BodyCorners(row.x_m, row.y_m, row.psi_rad, vehicle, body)) {
      out += "," + FormatCsvNumber(c[0]) + "," + FormatCsvNumber(c[1]);
    }
    out += "\n";
  }
  return out;
}

}  // namespace yawlab
