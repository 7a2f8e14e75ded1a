// The verbs module (the shared module yawlab_verbs): every verb, with the MPI session, for the
// command (cli/main.cc), which loads it for the command lines it does not run itself.
#include <iostream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "tuning/parallel_map.h"

// `yawlab ARGS...` (argv[0] the program) with every verb; returns the exit code. Under mpirun
// every rank runs the command (tuning/parallel_map.h); only rank 0 prints. A rank that fails on its
// own would leave the others waiting in the next collective: a failing command ends every rank
// (MPI_Abort) when there are several.
extern "C" __attribute__((visibility("default"))) int yawlab_verbs_main(int argc, char** argv) {
  const yawlab::MpiSession mpi(&argc, &argv);
  if (!yawlab::Ranks::root()) {
    std::cout.setstate(std::ios::badbit);
    std::cerr.setstate(std::ios::badbit);
  }
  const int code = yawlab::cli::RunCommandLine(std::vector<std::string>(argv + 1, argv + argc),
                                               yawlab::cli::FindVerb);
  if (code == 2) yawlab::AbortOtherRanks(code);
  return code;
}
