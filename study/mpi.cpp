// The World over the MPI transport (study/mpi_transport.hpp), which the
// module deconflict_mpi.so provides. CMake defines DECONFLICT_WITH_MPI for
// this file alone when the build has MPI (and so builds the module);
// without it the World is this process alone.
#include "study/mpi.hpp"

#include "optimizers/plugins.hpp"
#include "study/mpi_transport.hpp"

#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>

#ifndef DECONFLICT_WITH_MPI
#define DECONFLICT_WITH_MPI 0
#endif

namespace deconflict::mpi {

namespace {

std::optional<int> env_int(const char* name) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return std::nullopt;
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (*end != '\0' || value < 0 || value > 1 << 30) return std::nullopt;
  return static_cast<int>(value);
}

}  // namespace

bool built_with_mpi() { return DECONFLICT_WITH_MPI != 0; }

bool launched() { return env_int("OMPI_COMM_WORLD_SIZE") || env_int("PMIX_RANK") || env_int("PMI_RANK"); }

int launched_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const auto n = env_int(name)) return *n;
  return 0;
}

int launched_rank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
    if (const auto r = env_int(name)) return *r;
  return 0;
}

World::World() {
  if (!built_with_mpi() || !launched()) return;
  transport_ = module_function<TransportOpenFunction>("mpi", kTransportOpenSymbol)();
  rank_ = transport_->rank();
  size_ = transport_->size();
}

World::~World() = default;

long long World::min(long long value) const { return size_ > 1 ? transport_->min(value) : value; }

long long World::max(long long value) const { return size_ > 1 ? transport_->max(value) : value; }

std::vector<long long> World::sum(const std::vector<long long>& values) const {
  return size_ > 1 ? transport_->sum(values) : values;
}

void World::send(int to, const std::string& bytes) const {
  if (size_ == 1) throw std::logic_error("mpi::World::send: a world of one process");
  transport_->send(to, bytes);
}

std::string World::receive(int from) const {
  if (size_ == 1) throw std::logic_error("mpi::World::receive: a world of one process");
  return transport_->receive(from);
}

}  // namespace deconflict::mpi
