// ISO 3888-1 (double lane change) and ISO 3888-2 (obstacle avoidance) severe lane-change tracks,
// driven by the preview driver of validation/driver_model.h; cones hit and the highest entry
// speed passed (docs/validation.md, "ISO 3888").
//
// Tracks, for a vehicle (body) width W, in SAE ground axes (x along the track, y to the right);
// the car enters on the centreline of lane 1 (y = 0) and changes lanes to the LEFT (negative y),
// as in the standards' figures. Sections (length; lane width):
//   ISO 3888-1:  1: 15 m, 1.1 W + 0.25 m   2: 30 m (free)   3: 25 m, 1.2 W + 0.25 m
//                4: 25 m (free)   5: 15 m, 1.3 W + 0.25 m   6: 15 m, 1.3 W + 0.25 m   (125 m)
//                lane offset 3.5 m.
//   ISO 3888-2:  1: 12 m, 1.1 W + 0.25 m   2: 13.5 m (free)   3: 11 m, W + 1 m
//                4: 12.5 m (free)   5: 12 m, 1.3 W + 0.25 m but at least 3 m             (61 m)
//                lane 3's right boundary lies 1 m to the left of lane 1's left boundary.
// Lane-offset convention (public implementations differ, so it is a parameter): by default
// (kRightBoundaries) the 3.5 m of ISO 3888-1 is the lateral distance between the right-hand
// boundaries of lanes 1 and 3, and lanes 5-6 share lane 1's right-hand boundary; kCentrelines
// measures the 3.5 m between the lane centrelines and centres lanes 5-6 on lane 1's centreline.
// ISO 3888-2's exit lane 5 shares lane 1's right-hand boundary (both conventions).
// Cones (our placement): on both boundaries of every gated section, evenly spaced no more than
// 3 m apart, the first and last at the section's ends. The driver follows the track centreline:
// lane centres in the gated sections, half-cosine blends across the free sections, straight
// before and after.
//
// Body (BodyGeometry, our assumption for the paper car, whose Table 1 gives only the track): width
// = track width + 0.30 m (half of a 0.2 m tyre plus 0.05 m of body outboard of it on each side),
// overhang 0.85 m ahead of the front axle and 0.75 m behind the rear axle, a rectangle around the
// CG's axes. Cone hits: at every trace sample each of the four body corners is checked, while its
// x lies within a gated section, against that section's two boundaries; a corner beyond a
// boundary hits the cone of that boundary whose share of it (half-way to its neighbours) contains
// the corner's x. A run passes when no cone is hit, the rear of the body passes the end of the
// track, and the car has not spun (|beta| > the scenario's spin_beta_deg, 15 deg, at any plant
// step) before it does (LaneChangePassed). What happens after the track end does not count: ISO
// 3888-2 coasts, and a car that comes to rest (status `stopped`) or spins out after the end has
// passed; a car that stops or spins before it has not, nor has a run that diverged.
//
// Procedures: the car starts run_up_m before section 1 at the entry speed. ISO 3888-1: the speed
// is held (PI speed holder) throughout; ISO 3888-2: the driver holds it up to the track entry and
// then coasts (zero drive torque: "release the accelerator at the entry"). Highest entry speed
// passed (SearchSpeeds), which assumes neither that min_speed_kmh passes nor that passing is
// monotonic in speed: every speed of a coarse grid, min_speed_kmh, min + coarse_step_kmh, ... and
// max_speed_kmh, is run in ascending order; then every speed at resolution_kmh between the highest
// passing grid speed and the next grid speed. The answer is the highest speed passed of all those
// tried (NaN when none passed); every speed tried is reported, so islands show. A pass above the
// highest passing grid speed plus one coarse step, between two failing grid speeds, is not
// looked for.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "control/io/controller_io.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "validation/driver_model.h"
#include "validation/lq_preview_driver.h"

namespace yawlab {

enum class Iso3888Part { kDoubleLaneChange = 1, kObstacleAvoidance = 2 };
enum class LaneOffsetConvention { kRightBoundaries, kCentrelines };

struct TrackSection {
  int number = 0;  // 1-based, as in the standards
  double start_x_m = 0.0;
  double length_m = 0.0;
  bool gated = false;
  double left_y_m = 0.0;  // gated only: boundaries (left < right)
  double right_y_m = 0.0;
  double end_x_m() const { return start_x_m + length_m; }
  double width_m() const { return right_y_m - left_y_m; }
  double centre_y_m() const { return 0.5 * (left_y_m + right_y_m); }
};

struct Cone {
  double x_m = 0.0;
  double y_m = 0.0;
  int section = 0;                      // its section's number
  bool left = false;                    // on the left boundary
  double from_x_m = 0.0, to_x_m = 0.0;  // its share of the boundary
};

// The line the driver aims along: knots at the start and end of every gated lane (consecutive
// gated sections of one lane are one lane), joined by half-cosine blends. With the defaults the
// knots sit on the lane centres at the lanes' ends: the centreline with the blends filling the free
// sections. lane_use moves each lane's entry knot toward the lane it comes from and its exit knot
// toward the lane it goes to, by that fraction of the lane's slack (width - W) / 2;
// transition_extension_m starts each lane change that far before the end of a lane and ends it
// that far after the start of the next (the body's overhangs reach the gates before and after
// the CG does).
struct DriverLine {
  double lane_use = 0.0;
  double transition_extension_m = 0.0;
  // Instead of the knots: the smoothest line that keeps the body `clearance_m` inside every gate
  // (validation/smoothest_line.h); lane_use and transition_extension_m then do not apply.
  bool smoothest = false;
  double clearance_m = 0.1;
};

struct Track {
  Iso3888Part part = Iso3888Part::kDoubleLaneChange;
  std::string name;
  double vehicle_width_m = 0.0;
  LaneOffsetConvention convention = LaneOffsetConvention::kRightBoundaries;
  std::vector<TrackSection> sections;
  std::vector<Cone> cones;
  double start_x_m = 0.0;
  double end_x_m() const { return sections.empty() ? start_x_m : sections.back().end_x_m(); }
  // The y of the line the driver aims along at x (DriverLine below).
  double LineY(double x_m, const DriverLine& line) const;
  // That line as a path from x = 0 to the track's end + exit_m, 0.25 m spacing.
  Path DriverPath(const DriverLine& line, double exit_m = 60.0) const;
};

Track MakeIso3888Track(Iso3888Part part, double vehicle_width_m, double start_x_m,
                       LaneOffsetConvention convention = LaneOffsetConvention::kRightBoundaries);

struct BodyGeometry {
  double width_m = 1.63;
  double front_overhang_m = 0.85;
  double rear_overhang_m = 0.75;
};
BodyGeometry DefaultBody(const VehicleParamsd& vehicle);
// The driver's path along the smoothest line of `track` for this vehicle's body (DriverLine::
// smoothest), from x = 0 to the track's end + exit_m; solved once per course and body.
Path SmoothestDriverPath(const Track& track, const VehicleParamsd& vehicle,
                         const BodyGeometry& body, const DriverLine& line, double exit_m);

// The four body corners in the ground frame: front-left, front-right, rear-left, rear-right.
std::array<std::array<double, 2>, 4> BodyCorners(double x_m, double y_m, double psi_rad,
                                                 const VehicleParamsd& vehicle,
                                                 const BodyGeometry& body);

struct ConeCheck {
  int cones_hit = 0;
  std::vector<int> hit_cones;  // indices into Track::cones, ascending
  double max_excess_m = 0.0;   // the largest distance of a corner beyond a gated boundary
  // The smallest distance of a corner inside a gated boundary (< 0: beyond it, by max_excess_m);
  // infinite when no corner was in a gated section.
  double min_clearance_m = INFINITY;
  double first_hit_x_m = NAN;    // the corner's x at the first hit
  bool reached_end = false;      // the rear of the body passed the track's end
  double reached_end_t_s = NAN;  // the first trace sample at which it had
};
ConeCheck CheckCones(const Track& track, const std::vector<TraceRow>& trace,
                     const VehicleParamsd& vehicle, const BodyGeometry& body);

// Who drives the lane changes: the LQ preview tracker (validation/lq_preview_driver.h) along the
// smoothest line (the default), or the single-point preview driver along the lane-centre line.
enum class LaneChangeDriver { kPreview, kLqPreview };
const char* LaneChangeDriverName(LaneChangeDriver driver);  // "preview", "lq_preview"
// The driver of that name; false for an unknown one.
bool ParseLaneChangeDriver(const std::string& name, LaneChangeDriver* driver);

struct LaneChangeConfig {
  double run_up_m = 30.0;
  double exit_m = 60.0;  // path beyond the track; the run ends when the car is half-way into it
  LaneOffsetConvention convention = LaneOffsetConvention::kRightBoundaries;
  LaneChangeDriver driver_kind = LaneChangeDriver::kLqPreview;
  PreviewDriverConfig driver;
  LqPreviewDriverConfig lq_driver;
  DriverLine line;  // set for the driver by UseDriver (the constructor: the default driver's)
  double log_dt_s = 0.005;
  double min_speed_kmh = 40.0;
  double max_speed_kmh = 140.0;
  double coarse_step_kmh = 5.0;  // the grid of the speed search
  double resolution_kmh = 1.0;   // its refinement above the highest passing grid speed
  LaneChangeConfig() { UseDriver(driver_kind); }
  // Sets driver_kind and the line that driver follows (line.smoothest for the LQ tracker).
  void UseDriver(LaneChangeDriver driver);
};

struct LaneChangeRun {
  double entry_speed_kmh = 0.0;           // commanded (initial) speed
  double measured_entry_speed_kmh = NAN;  // vx as the CG crosses the track entry
  double exit_speed_kmh = NAN;            // vx as the CG crosses the track end
  RunStatus status = RunStatus::kCompleted;
  std::string message;
  ConeCheck cones;
  bool spun_before_end = false;  // |beta| > spin_beta_deg before the body passed the end (or at
                                 // all, if it never did)
  bool passed = false;
  double peak_abs_beta_deg = 0.0;
  double peak_abs_ay_mps2 = 0.0;
  double max_abs_steer_sw_deg = 0.0;
  std::vector<TraceRow> trace;  // kept only when asked for
};

// The scenario of one run: `base` (vehicle, plant, friction) at `speed_kmh`, long enough to pass
// the track and half the exit.
Scenario LaneChangeScenario(const Scenario& base, const Track& track, double speed_kmh,
                            const LaneChangeConfig& config);
LaneChangeRun RunLaneChange(const Scenario& base, const ControllerSpec& spec, Iso3888Part part,
                            double speed_kmh, const LaneChangeConfig& config, bool keep_trace);

// The pass rule: no cone hit, the body passed the track end, no spin before it, not diverged (a
// run that stopped or spun after the end passes).
bool LaneChangePassed(RunStatus status, const ConeCheck& cones, bool spun_before_end);

struct SpeedSearch {
  Iso3888Part part = Iso3888Part::kDoubleLaneChange;
  double mu = NAN;
  double highest_passed_kmh = NAN;  // NaN: even min_speed_kmh fails
  bool passed_at_max = false;       // max_speed_kmh passed: the answer is ">= max"
  std::vector<LaneChangeRun> runs;  // every speed tried, in the order tried (no traces)
  LaneChangeRun best;               // the run at highest_passed_kmh, with its trace
  LaneChangeRun first_fail;  // with its trace: the lowest failing speed above highest_passed_kmh
                             // (the lowest failing speed when none passed); empty if none
};
SpeedSearch SearchHighestPassedSpeed(const Scenario& base, const ControllerSpec& spec,
                                     Iso3888Part part, const LaneChangeConfig& config);
// The search itself (see the header comment), on any runner: run(speed_kmh) returns the run at
// that entry speed with its trace. part and mu of the result are left to the caller.
SpeedSearch SearchSpeeds(const LaneChangeConfig& config,
                         const std::function<LaneChangeRun(double speed_kmh)>& run);

const char* Iso3888PartName(Iso3888Part part);
// The track's dimensions as a Markdown table; its cones as CSV (x_m, y_m, section, left) and a
// run's CG path and body corners as CSV (x_m, y_m, fl_x_m, fl_y_m, ..., rr_y_m), for plots.
std::string TrackMarkdown(const Track& track);
std::string TrackConesCsv(const Track& track);
std::string BodyPathCsv(const std::vector<TraceRow>& trace, const VehicleParamsd& vehicle,
                        const BodyGeometry& body);

}  // namespace yawlab
