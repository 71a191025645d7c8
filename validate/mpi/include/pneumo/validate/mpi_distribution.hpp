// MPI_COMM_WORLD as a validate::Distribution, for the programs that distribute their Monte Carlo
// runs over MPI ranks (`mpirun -n P pneumo validate ...`). This header does not include mpi.h:
// only this library (pneumo::validate_mpi) links MPI.
#pragma once

#include <memory>

#include "pneumo/validate/distribution.hpp"

namespace pneumo::validate {

class MpiSession {
 public:
  // Initializes MPI (MPI_THREAD_FUNNELED: only the calling thread talks to MPI) when an MPI
  // launcher started this process (mpirun, mpiexec, srun: their environment says so); else
  // returns null and MPI is not touched, so that a program run alone starts as fast as ever.
  static std::unique_ptr<MpiSession> StartIfLaunched(int* argc, char*** argv);
  ~MpiSession();  // MPI_Finalize
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  const Distribution& distribution() const;
  // MPI_Abort: ends every rank (one rank's error would leave the others waiting in a collective).
  [[noreturn]] void Abort(int exit_code) const;

 private:
  MpiSession();
  std::unique_ptr<Distribution> world_;
};

}  // namespace pneumo::validate
