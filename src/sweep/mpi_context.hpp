#pragma once
// The sweep's view of MPI: which rank this process is among how many, a
// barrier that does not spin a core while other ranks still compute, and a
// sum over ranks. Built against MPI only when CMake found it
// (MILLSENSE_HAVE_MPI); MPI is initialised only when the process was started
// by an MPI launcher, so a plain `millsense sweep` never touches it.
#include <string>

namespace ms::sweep {

/// True if this build has MPI support.
bool mpi_built();
/// The world size an MPI launcher announced in the environment (mpirun,
/// mpiexec, srun with PMI/PMIx), 1 if none.
int launcher_world_size();

class MpiContext {
  public:
    /// Initialise MPI if launched by an MPI launcher with more than one rank.
    /// Throws ms::Error if that happens in a build without MPI.
    MpiContext();
    ~MpiContext(); // MPI_Finalize, or MPI_Abort when unwinding an exception with > 1 rank
    MpiContext(const MpiContext&) = delete;
    MpiContext& operator=(const MpiContext&) = delete;

    int rank() const { return rank_; }
    int size() const { return size_; }
    /// Ranks on this node (for dividing the node's cores), 1 without MPI.
    int local_size() const { return local_size_; }
    /// Wait for every rank, sleeping between polls.
    void barrier();
    /// Sum of v over the ranks.
    long sum(long v);
    /// A rank that stops early (signal): end the whole job, since the
    /// others would wait for it at the barrier. No-op with one rank.
    void abort_others(int exit_code);
    /// "rank 1/2 " or "" without MPI (message prefix).
    std::string prefix() const;

  private:
    int rank_ = 0, size_ = 1, local_size_ = 1;
    bool initialised_ = false;
};

} // namespace ms::sweep
