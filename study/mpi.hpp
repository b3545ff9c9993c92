// The processes of an MPI job, as far as `study run` needs them: started by
// mpirun (or srun), each process is one rank; otherwise the world is this
// process alone. MPI itself is in the module deconflict_mpi.so
// (study/mpi_transport.hpp), loaded only when a launcher started this
// process, so the program links no MPI library; a build without MPI
// (DECONFLICT_MPI=OFF, or no libopenmpi-dev) has no module and a world of
// one, and says so through built_with_mpi().
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace deconflict::mpi {

class Transport;

// Whether this build can talk MPI.
bool built_with_mpi();

// Whether an MPI launcher started this process, from the variables it sets
// (OMPI_COMM_WORLD_SIZE for Open MPI's mpirun, PMIX_RANK for PMIx launchers
// such as srun --mpi=pmix, PMI_RANK for PMI ones), and the number of
// processes it started when it says (0 when unknown).
bool launched();
int launched_size();
// This process's rank as the launcher says it (0 when it does not).
int launched_rank();

// While alive, the MPI job this process belongs to: the module is loaded and
// MPI initialised only when the build has MPI and launched() says a
// launcher started us (a plain run loads no MPI at all), and MPI is
// finalised at the end; InputError, one line, when the module is missing.
// Only the thread that made the World may use it. The collective calls must be made
// by every rank in the same order; waiting ranks sleep between polls rather
// than spinning, so a rank that finished early leaves its core to the others.
class World {
 public:
  World();
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  // Collective: the smallest and the largest of every rank's value, and the
  // element-wise sums of every rank's values (the same length on every rank).
  long long min(long long value) const;
  long long max(long long value) const;
  std::vector<long long> sum(const std::vector<long long>& values) const;

  // Point to point: any number of bytes (sent in pieces of at most 1 GiB).
  void send(int to, const std::string& bytes) const;
  std::string receive(int from) const;

 private:
  std::unique_ptr<Transport> transport_;  // null in a world of one
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace deconflict::mpi
