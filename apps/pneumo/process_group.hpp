// The processes that run one pneumo command together: this one alone, or the ranks of an MPI
// launch (`mpirun -n P pneumo validate|tune ...`, when pneumo was built with MPI). Every rank
// runs the whole command on the same inputs and shares the Monte Carlo runs
// (validate/distribution.hpp); rank 0 alone prints and writes files, the others are silent.
#pragma once

#include <memory>
#include <string>

#include "pneumo/validate/distribution.hpp"

namespace pneumo::apps {

class ProcessGroup {
 public:
  // Starts MPI when an MPI launcher started this process (and pneumo has MPI), else nothing.
  ProcessGroup(int* argc, char*** argv);
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  // Throws std::invalid_argument for a command that does not share its runs, under P > 1 ranks
  // (each rank would do all the work and write the same files).
  void RequireDistributable(const std::string& command) const;
  // Prints "pneumo: WHAT" (rank 0; "pneumo (rank R of P): WHAT" on the others, which otherwise
  // print nothing) and returns `exit_code`; under P > 1 ranks it ends them all instead
  // (MPI_Abort), since the others may be waiting for this one.
  int Fail(const std::string& what, int exit_code);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The distribution of the group main started (null: this process alone), and whether this
// process prints and writes (rank 0, or alone).
const validate::Distribution* ProcessDistribution();
bool IsLeader();

}  // namespace pneumo::apps
