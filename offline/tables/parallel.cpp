// Serial and MPI communicators for the table builder (offline/tables/parallel.h).
#include "offline/tables/parallel.h"

#include <cstdlib>

#include "common/errors.h"

#ifdef VASOTONE_HAVE_MPI
#include <mpi.h>
#endif

namespace vasotone::offline {

namespace {
class Serial final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void barrier() override {}
  bool all(bool ok) override { return ok; }
  std::string describe() const override { return "serial"; }
};

#ifdef VASOTONE_HAVE_MPI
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
  void barrier() override { MPI_Barrier(MPI_COMM_WORLD); }
  bool all(bool ok) override {
    int in = ok ? 1 : 0, out = 0;
    MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
    return out != 0;
  }
  std::string describe() const override { return "MPI, " + std::to_string(size_) + " ranks"; }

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
