// Serial and MPI communicators for the table builder (offline/tables/parallel.h).
#include "offline/tables/parallel.h"

#include <chrono>
#include <cstdlib>
#include <thread>

#include "common/errors.h"

#ifdef VASOTONE_HAVE_MPI
#include <mpi.h>
#endif

namespace vasotone::offline {

namespace {
class LocalCounter final : public SharedCounter {
 public:
  long next() override { return n_++; }

 private:
  long n_ = 0;
};

class Serial final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void barrier() override {}
  bool all(bool ok) override { return ok; }
  std::string describe() const override { return "serial"; }
  std::unique_ptr<SharedCounter> shared_counter() override { return std::make_unique<LocalCounter>(); }
};

#ifdef VASOTONE_HAVE_MPI
// One long in an MPI window on rank 0, incremented with MPI_Fetch_and_op under a passive-target lock: no rank
// has to serve requests, so rank 0 computes points like the others.
class MpiCounter final : public SharedCounter {
 public:
  MpiCounter() {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    const MPI_Aint bytes = rank == 0 ? static_cast<MPI_Aint>(sizeof(long)) : 0;
    MPI_Win_allocate(bytes, sizeof(long), MPI_INFO_NULL, MPI_COMM_WORLD, &base_, &win_);
    if (rank == 0) {
      MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, win_);
      *base_ = 0;
      MPI_Win_unlock(0, win_);
    }
    MPI_Barrier(MPI_COMM_WORLD);
  }
  ~MpiCounter() override {
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (!finalised) MPI_Win_free(&win_);
  }
  long next() override {
    const long one = 1;
    long got = -1;
    MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, win_);
    MPI_Fetch_and_op(&one, &got, MPI_LONG, 0, 0, MPI_SUM, win_);
    MPI_Win_unlock(0, win_);
    return got;
  }

 private:
  long* base_ = nullptr;
  MPI_Win win_ = MPI_WIN_NULL;
};

class Mpi final : public Communicator {
 public:
  Mpi() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      MPI_Init(nullptr, nullptr);
      owner_ = true;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~Mpi() override {
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (owner_ && !finalised) MPI_Finalize();
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  // A barrier that sleeps while it waits: Open MPI's MPI_Barrier polls, and a rank that waits (for rank 0's
  // training in `run --build-tables`, for the last points of a build) would take a core from the one still working.
  void barrier() override {
    MPI_Request request = MPI_REQUEST_NULL;
    MPI_Ibarrier(MPI_COMM_WORLD, &request);
    for (int done = 0;;) {
      MPI_Test(&request, &done, MPI_STATUS_IGNORE);
      if (done) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  bool all(bool ok) override {
    int in = ok ? 1 : 0, out = 0;
    MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
    return out != 0;
  }
  std::string describe() const override { return "MPI, " + std::to_string(size_) + " ranks"; }
  std::unique_ptr<SharedCounter> shared_counter() override { return std::make_unique<MpiCounter>(); }

 private:
  int rank_ = 0, size_ = 1;
  bool owner_ = false;
};
#endif
}  // namespace

std::unique_ptr<Communicator> serial_communicator() { return std::make_unique<Serial>(); }

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (const char* s = std::getenv(v); s && *s) return true;
  return false;
}

bool have_mpi() {
#ifdef VASOTONE_HAVE_MPI
  return true;
#else
  return false;
#endif
}

std::unique_ptr<Communicator> world_communicator() {
  if (!launched_by_mpi()) return serial_communicator();
#ifdef VASOTONE_HAVE_MPI
  return std::make_unique<Mpi>();
#else
  throw InputError("started by an MPI launcher, but this vasotone was built without MPI "
                   "(configure with -DVASOTONE_WITH_MPI=ON and Open MPI installed, or run serially / use --shard)");
#endif
}

}  // namespace vasotone::offline
