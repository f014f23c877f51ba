#pragma once

// The MPI implementation of WorkGroup (core/work_group.hpp). Only the command line links it, and
// only when built with GRASPMAP_MPI: the library modules and the Python module never see MPI.

#include <memory>

#include "graspmap/core/work_group.hpp"

namespace graspmap {

/// True when an MPI launcher started this process: Open MPI's mpirun/mpiexec
/// (OMPI_COMM_WORLD_SIZE), or a PMI or PMIx launcher such as Slurm's srun or MPICH's Hydra
/// (PMI_SIZE, PMIX_RANK). A plain run is not, so it never initialises MPI: no singleton runtime
/// is started, nothing printed, no time spent.
bool launched_by_mpi();

/// MPI_COMM_WORLD. Collectives are non-blocking ones waited for with short sleeps (no busy
/// polling while a rank waits for the others). Initialises MPI (funneled: only the constructing
/// thread calls MPI) and finalises it when destroyed; at most one per process.
class MpiWorkGroup final : public WorkGroup {
 public:
  MpiWorkGroup();
  ~MpiWorkGroup() override;
  MpiWorkGroup(const MpiWorkGroup&) = delete;
  MpiWorkGroup& operator=(const MpiWorkGroup&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void broadcast(std::vector<std::uint8_t>& bytes) override;
  std::vector<std::vector<std::uint8_t>> gather(const std::vector<std::uint8_t>& bytes) override;
  /// Ends every rank of the job with `code` (MPI_Abort): a rank that failed alone must not leave
  /// the others waiting in a collective call.
  [[noreturn]] void abort(int code);

 private:
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace graspmap
