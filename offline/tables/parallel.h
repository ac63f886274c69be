#pragma once
// Ranks of a distributed table build. The same command runs serially or under `mpirun -np N`; MPI is
// optional at build time (VASOTONE_HAVE_MPI, set by the root CMakeLists when MPI is found) and is only
// initialised when the process was started by an MPI launcher, so a plain `vasotone tables build`
// never touches MPI.
#include <memory>
#include <string>

namespace vasotone::offline {

// A counter shared by all ranks: next() returns 0, 1, 2, ... in the order the calls reach it, each value
// to exactly one caller. The table builder deals grid points with it (dynamic schedule).
class SharedCounter {
 public:
  virtual ~SharedCounter() = default;
  virtual long next() = 0;
};

class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual void barrier() = 0;
  // Logical AND of `ok` over all ranks (collective).
  virtual bool all(bool ok) = 0;
  virtual std::string describe() const = 0;
  // A new counter starting at 0 (collective: every rank calls it; destroy it on every rank too).
  virtual std::unique_ptr<SharedCounter> shared_counter() = 0;
};

std::unique_ptr<Communicator> serial_communicator();

// True if an MPI launcher started this process (Open MPI, MPICH/PMI, PMIx environment variables).
bool launched_by_mpi();
// True if this vasotone was built with MPI.
bool have_mpi();
// MPI_COMM_WORLD when launched_by_mpi() and have_mpi(); MPI is initialised on the first call and
// finalised when the returned object is destroyed. A serial communicator otherwise. Throws InputError
// if launched by mpirun but built without MPI (every rank would build the whole table).
std::unique_ptr<Communicator> world_communicator();

}  // namespace vasotone::offline
