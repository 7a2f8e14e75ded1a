// Byte encodings (tuning/byte_codec.h) of the standard tests' results, for runs that suite and
// tune --spec spread over MPI ranks (tuning/parallel_map.h). One field list per struct, used both
// ways; trivially copyable parts (Metrics, TraceRow, LinearFit, YawRatePeak, CaseResult) travel as
// bytes. A field added to one of these structs must be added here: tests/cli/montecarlo_test.cc
// compares suite's files under mpirun -np 2 with one process's, byte for byte.
#pragma once

#include "tuning/byte_codec.h"
#include "validation/comparison.h"
#include "validation/fmvss126.h"
#include "validation/iso3888.h"
#include "validation/iso7401.h"

namespace yawlab {

template <class Io, class R, IfType<Fmvss126Events, R> = 0>
void Fields(Io& io, R& r) {
  io(r.ok);
  io(r.error);
  io(r.zeroing_end_s);
  io(r.bos_s);
  io(r.reversal_s);
  io(r.cos_s);
  io(r.direction);
}

template <class Io, class R, IfType<Fmvss126Figures, R> = 0>
void Fields(Io& io, R& r) {
  io(r.events);
  io(r.peak);
  io(r.yaw_rate_1000_degps);
  io(r.yaw_rate_1750_degps);
  io(r.ratio_1000);
  io(r.ratio_1750);
  io(r.lateral_displacement_m);
  io(r.ground_lateral_displacement_m);
  io(r.displacement_applies);
  io(r.pass_1000);
  io(r.pass_1750);
  io(r.pass_displacement);
  io(r.peak_abs_beta_rad);
  io(r.pass_peak);
  io(r.pass_spin);
  io(r.pass);
  io(r.note);
}

template <class Io, class R, IfType<SwdRun, R> = 0>
void Fields(Io& io, R& r) {
  io(r.direction);
  io(r.multiple);
  io(r.amplitude_deg);
  io(r.status);
  io(r.message);
  io(r.figures);
  io(r.metrics);
  io(r.trace);
}

template <class Io, class R, IfType<SisRun, R> = 0>
void Fields(Io& io, R& r) {
  io(r.figures.ok);
  io(r.figures.error);
  io(r.figures.direction);
  io(r.figures.a_deg);
  io(r.figures.fit);
  io(r.figures.window_from_s);
  io(r.figures.window_to_s);
  io(r.figures.min_speed_kmh);
  io(r.figures.max_speed_kmh);
  io(r.status);
  io(r.message);
}

template <class Io, class R, IfType<StepResponseMetrics, R> = 0>
void Fields(Io& io, R& r) {
  io(r.ok);
  io(r.error);
  io(r.t0_s);
  io(r.steady_input);
  io(r.steady_value);
  io(r.gain);
  io(r.response_time_s);
  io(r.peak_time_s);
  io(r.peak_value);
  io(r.overshoot);
  io(r.steady_drift);
}

template <class Io, class R, IfType<Iso7401Result, R> = 0>
void Fields(Io& io, R& r) {
  io(r.amplitude_deg);
  io(r.status);
  io(r.message);
  io(r.yaw_rate);
  io(r.ay);
  io(r.steady_speed_kmh);
  io(r.runs);
  io(r.trace);
}

template <class Io, class R, IfType<Iso4138Result, R> = 0>
void Fields(Io& io, R& r) {
  io(r.ok);
  io(r.error);
  io(r.direction);
  io(r.status);
  io(r.message);
  io(r.fit);
  io(r.mean_speed_mps);
  io(r.steer_gradient_deg_per_g);
  io(r.ackermann_gradient_deg_per_g);
  io(r.understeer_gradient_deg_per_g);
  io(r.steer_at_target_ay_deg);
  io(r.max_ay_mps2);
  io(r.trace);
}

template <class Io, class R, IfType<LaneChangeRun, R> = 0>
void Fields(Io& io, R& r) {
  io(r.entry_speed_kmh);
  io(r.measured_entry_speed_kmh);
  io(r.exit_speed_kmh);
  io(r.status);
  io(r.message);
  io(r.cones.cones_hit);
  io(r.cones.hit_cones);
  io(r.cones.max_excess_m);
  io(r.cones.min_clearance_m);
  io(r.cones.first_hit_x_m);
  io(r.cones.reached_end);
  io(r.cones.reached_end_t_s);
  io(r.spun_before_end);
  io(r.passed);
  io(r.peak_abs_beta_deg);
  io(r.peak_abs_ay_mps2);
  io(r.max_abs_steer_sw_deg);
  io(r.trace);
}

template <class Io, class R, IfType<SpeedSearch, R> = 0>
void Fields(Io& io, R& r) {
  io(r.part);
  io(r.mu);
  io(r.highest_passed_kmh);
  io(r.passed_at_max);
  io(r.runs);
  io(r.best);
  io(r.first_fail);
}

template <class Io, class R, IfType<ComparisonRun, R> = 0>
void Fields(Io& io, R& r) {
  io(r.scenario);
  io(r.controller);
  io(r.status);
  io(r.message);
  io(r.metrics);
}

template <class Io, class R, IfType<ComparisonResult, R> = 0>
void Fields(Io& io, R& r) {
  io(r.runs);
  io(r.plot_files);
  io(r.warnings);
}

}  // namespace yawlab
