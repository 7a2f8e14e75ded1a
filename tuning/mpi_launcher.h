// Whether an MPI launcher started this process (mpirun, mpiexec, srun with PMI or PMIx). Header
// only: the command asks it before it loads anything that links MPI (cli/command_line.cc), and
// ParallelRun's MPI session asks it before MPI_Init (tuning/parallel_map.cc).
#pragma once

#include <cstdlib>

namespace yawlab {

inline bool LaunchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    const char* value = std::getenv(v);
    if (value != nullptr && *value != '\0') return true;
  }
  return false;
}

}  // namespace yawlab
