// The stages of `yawlab suite` (validation/suite.h RunSuite): its inputs, and the runs of each
// standard test, spread over threads and MPI ranks (tuning/parallel_map.h). Internal to the suite.
#pragma once

#include <string>
#include <vector>

#include "control/io/controller_io.h"
#include "sim/scenario.h"
#include "validation/suite.h"

namespace yawlab {

// What the suite runs on, loaded from SuiteOptions. Throws InputError for a bad file.
struct SuiteInputs {
  std::string base_file;                 // the standard tests' base scenario file
  Scenario base;                         // its vehicle, plant and road (the vehicle file's)
  std::vector<std::string> paper_files;  // the paper's scenarios ...
  std::vector<Scenario> paper;           // ... loaded (the vehicle file's vehicle)
  std::vector<ControllerSpec> specs;     // "none", then the tested controller unless it is none
  ControllerSpec tested;                 // the controller file of SuiteOptions::controller
};
SuiteInputs LoadSuiteInputs(const SuiteOptions& options);

// One result slot per controller of `inputs.specs`, labelled with its name (made unique with _2,
// _3, ...), its series sized by `options`.
std::vector<SuiteControllerResult> ControllerSlots(const SuiteInputs& inputs,
                                                   const SuiteOptions& options);

// Stage 1, over `jobs` threads and the ranks: the paper's comparison (writes OUT/paper itself, on
// the root rank), each controller's chain (FMVSS 126 slowly increasing steer for A, the ISO 4138
// ramps up to 2A, the ISO 7401 step at the ramp's target-ay angle) and its ISO 3888 speed
// searches. Fills result->paper and every controller's sis, a_deg, iso4138, iso7401 and
// lane_change.
void RunFirstStage(const SuiteInputs& inputs, const SuiteOptions& options, int jobs,
                   SuiteResult* result);

// Stage 2: each controller's FMVSS 126 sine-with-dwell series from its A (both directions), the
// traces kept of the left runs nearest 5A and at the final amplitude. Fills fmvss126.runs.
void RunSineWithDwellStage(const Scenario& base, const SuiteOptions& options, int jobs,
                           SuiteResult* result);

}  // namespace yawlab
