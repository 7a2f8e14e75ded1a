// yawlab-verbs: every verb, with the MPI session. The command (cli/main.cc) runs simulate and
// compare itself and replaces itself by this program (exec) for every other command line, so that
// the command stays a static binary that loads no library, and this one loads MPI, Ceres and
// NLopt.
#include <iostream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "tuning/parallel_map.h"

// `yawlab ARGS...` (argv[0] the command's) with every verb. Under mpirun every rank runs the
// command (tuning/parallel_map.h); only rank 0 prints. A rank that fails on its own would leave
// the others waiting in the next collective: a failing command ends every rank (MPI_Abort) when
// there are several.
int main(int argc, char** argv) {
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
