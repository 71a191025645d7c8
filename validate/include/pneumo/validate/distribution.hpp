// How the runs of one Monte Carlo are shared among processes (MPI ranks, or any other launcher).
//
// Every process runs the same program on the same inputs (SPMD). For each batch of runs the
// process of rank r runs the positions j with j mod size() == r, on its own threads, and the
// results are exchanged with AllGather, so that every process ends with every result at its
// position: the same results as one process, whatever the number of processes.
// The Monte Carlo sees only this interface: the validate library never links MPI
// (validate/mpi/ implements it with MPI, for the programs that want it).
#pragma once

#include <string>
#include <vector>

namespace pneumo::validate {

class Distribution {
 public:
  virtual ~Distribution() = default;
  virtual int rank() const = 0;  // this process, in [0, size())
  virtual int size() const = 0;  // >= 1
  // Collective (every process calls it, in the same order): every process's `mine`, by rank.
  virtual std::vector<std::string> AllGather(const std::string& mine) const = 0;
};

}  // namespace pneumo::validate
