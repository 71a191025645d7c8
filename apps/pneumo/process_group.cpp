#include "process_group.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#ifdef PNEUMO_HAVE_MPI
#include "pneumo/validate/mpi_distribution.hpp"
#endif

namespace pneumo::apps {
namespace {

const validate::Distribution* g_distribution = nullptr;

}  // namespace

struct ProcessGroup::Impl {
#ifdef PNEUMO_HAVE_MPI
  std::unique_ptr<validate::MpiSession> mpi;
#endif
  int saved_stderr{-1};  // the real stderr of a silenced rank, for its errors
  int launched_without_mpi{0};  // ranks an MPI launcher started, for a pneumo without MPI
};

ProcessGroup::ProcessGroup(int* argc, char*** argv) : impl_(std::make_unique<Impl>()) {
#ifdef PNEUMO_HAVE_MPI
  impl_->mpi = validate::MpiSession::StartIfLaunched(argc, argv);
  if (impl_->mpi) g_distribution = &impl_->mpi->distribution();
#else
  (void)argc, (void)argv;
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* size = std::getenv(name)) impl_->launched_without_mpi = std::atoi(size);
#endif
  if (IsLeader()) return;
  // Ranks other than 0 compute what rank 0 computes: one copy of every line is enough.
  std::fflush(stdout), std::fflush(stderr);
  impl_->saved_stderr = ::dup(2);
  const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (null >= 0) {
    ::dup2(null, 1), ::dup2(null, 2);
    ::close(null);
  }
}

ProcessGroup::~ProcessGroup() {
  std::fflush(stdout), std::fflush(stderr);
  g_distribution = nullptr;
}

void ProcessGroup::RequireDistributable(const std::string& command) const {
  if (impl_->launched_without_mpi > 1)
    throw std::invalid_argument("this pneumo was built without MPI: under mpirun each of the " +
                                std::to_string(impl_->launched_without_mpi) +
                                " processes would run the whole " + command +
                                " (build with libopenmpi-dev installed, or use validate --shard K/N)");
  const validate::Distribution* d = ProcessDistribution();
  if (d == nullptr || d->size() == 1 || command == "validate" || command == "tune") return;
  throw std::invalid_argument("pneumo " + command + " runs on one process: under mpirun (" +
                              std::to_string(d->size()) + " ranks) only validate and tune share their runs");
}

int ProcessGroup::Fail(const std::string& what, int exit_code) {
  const validate::Distribution* d = ProcessDistribution();
  if (d == nullptr || d->size() == 1) {
    std::fprintf(stderr, "pneumo: %s\n", what.c_str());
    return exit_code;
  }
  if (IsLeader()) {
    std::fprintf(stderr, "pneumo: %s\n", what.c_str());
    std::fflush(stderr);
  } else if (impl_->saved_stderr >= 0) {
    const std::string line = "pneumo (rank " + std::to_string(d->rank()) + " of " + std::to_string(d->size()) +
                             "): " + what + "\n";
    if (::write(impl_->saved_stderr, line.data(), line.size()) < 0) {
      // Nothing more to do: the exit code still says it failed.
    }
  }
#ifdef PNEUMO_HAVE_MPI
  std::fflush(stdout);
  impl_->mpi->Abort(exit_code);
#endif
  return exit_code;
}

const validate::Distribution* ProcessDistribution() { return g_distribution; }

bool IsLeader() { return g_distribution == nullptr || g_distribution->rank() == 0; }

}  // namespace pneumo::apps
