#include "pneumo/validate/mpi_distribution.hpp"

// The deprecated C++ bindings are not used (and would need libmpi_cxx).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <climits>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace pneumo::validate {
namespace {

// MPI_Init, MPI_Comm_rank and MPI_Finalize are also defined, as single-process stubs, by the
// sequential MUMPS that Ipopt links (libmumps_common_seq), and the loader may bind our calls to
// those (rank 0 on every process, no finalize). Their PMPI_ names, which every MPI library
// exports and MUMPS does not, reach the real MPI.

void Check(int status, const char* call) {
  if (status != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + call + " failed");
}

class WorldDistribution final : public Distribution {
 public:
  WorldDistribution() {
    Check(PMPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
    Check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  std::vector<std::string> AllGather(const std::string& mine) const override {
    // Sizes first, then the bytes (MPI counts are int: a share must stay under 2 GiB).
    long long length = static_cast<long long>(mine.size());
    std::vector<long long> lengths(static_cast<std::size_t>(size_));
    Check(MPI_Allgather(&length, 1, MPI_LONG_LONG, lengths.data(), 1, MPI_LONG_LONG, MPI_COMM_WORLD),
          "MPI_Allgather");
    std::vector<int> counts(lengths.size()), offsets(lengths.size());
    long long total = 0;
    for (std::size_t r = 0; r < lengths.size(); ++r) {
      offsets[r] = static_cast<int>(total);
      counts[r] = static_cast<int>(lengths[r]);
      total += lengths[r];
      if (total > INT_MAX) throw std::runtime_error("MPI: the gathered results exceed 2 GiB");
    }
    std::string all(static_cast<std::size_t>(total), '\0');
    Check(MPI_Allgatherv(mine.data(), static_cast<int>(length), MPI_CHAR, all.data(), counts.data(),
                         offsets.data(), MPI_CHAR, MPI_COMM_WORLD),
          "MPI_Allgatherv");
    std::vector<std::string> out;
    for (std::size_t r = 0; r < lengths.size(); ++r)
      out.push_back(all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(counts[r])));
    return out;
  }

 private:
  int rank_{0}, size_{1};
};

// Set by the launchers: OpenMPI's mpirun, MPICH's Hydra (and Slurm's PMI2), PMIx (srun --mpi=pmix).
bool LaunchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

}  // namespace

std::unique_ptr<MpiSession> MpiSession::StartIfLaunched(int* argc, char*** argv) {
  if (!LaunchedByMpi()) return nullptr;
  int provided = 0;
  Check(PMPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  return std::unique_ptr<MpiSession>(new MpiSession());
}

MpiSession::MpiSession() : world_(std::make_unique<WorldDistribution>()) {}

MpiSession::~MpiSession() { PMPI_Finalize(); }

const Distribution& MpiSession::distribution() const { return *world_; }

void MpiSession::Abort(int exit_code) const {
  MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::exit(exit_code);  // MPI_Abort does not return; the compiler does not know it
}

}  // namespace pneumo::validate
