#include "sweep/mpi_context.hpp"

#include <chrono>
#include <cstdlib>
#include <exception>
#include <thread>

#include <fmt/format.h>

#include "common/error.hpp"

#ifdef MILLSENSE_HAVE_MPI
#include <mpi.h>
#endif

namespace ms::sweep {
namespace {

int env_int(const char* name) {
    const char* v = std::getenv(name);
    if (!v || !*v) return 0;
    return std::atoi(v);
}

} // namespace

bool mpi_built() {
#ifdef MILLSENSE_HAVE_MPI
    return true;
#else
    return false;
#endif
}

int launcher_world_size() {
    // OpenMPI's mpirun; MPICH/Hydra and Slurm's PMI; PMIx (srun --mpi=pmix)
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"})
        if (const int n = env_int(name); n > 0) return n;
    return 1;
}

MpiContext::MpiContext() {
    const int world = launcher_world_size();
    if (world <= 1) return;
#ifdef MILLSENSE_HAVE_MPI
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    initialised_ = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    MPI_Comm node;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
    MPI_Comm_size(node, &local_size_);
    MPI_Comm_free(&node);
#else
    throw Error(fmt::format("started by an MPI launcher with {} ranks, but this millsense was built without "
                            "MPI (install libopenmpi-dev and rebuild), so every rank would run every case. "
                            "Run one process, or split the grid with --shard i/n and `millsense sweep-merge`",
                            world));
#endif
}

MpiContext::~MpiContext() {
#ifdef MILLSENSE_HAVE_MPI
    if (!initialised_) return;
    // A rank that fails alone would leave the others waiting in the barrier forever.
    if (std::uncaught_exceptions() > 0 && size_ > 1) MPI_Abort(MPI_COMM_WORLD, 1);
    MPI_Finalize();
#endif
}

void MpiContext::barrier() {
#ifdef MILLSENSE_HAVE_MPI
    if (!initialised_) return;
    // MPI_Barrier busy-polls: a rank that finished early would burn a core
    // the other ranks' simulations need for as long as they run.
    MPI_Request req;
    MPI_Ibarrier(MPI_COMM_WORLD, &req);
    int done = 0;
    while (MPI_Test(&req, &done, MPI_STATUS_IGNORE), !done)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
#endif
}

long MpiContext::sum(long v) {
#ifdef MILLSENSE_HAVE_MPI
    if (!initialised_) return v;
    long total = 0;
    MPI_Allreduce(&v, &total, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    return total;
#else
    return v;
#endif
}

void MpiContext::abort_others(int exit_code) {
#ifdef MILLSENSE_HAVE_MPI
    if (initialised_ && size_ > 1) MPI_Abort(MPI_COMM_WORLD, exit_code);
#else
    (void)exit_code;
#endif
}

std::string MpiContext::prefix() const {
    return size_ > 1 ? fmt::format("rank {}/{} ", rank_, size_) : std::string();
}

} // namespace ms::sweep
