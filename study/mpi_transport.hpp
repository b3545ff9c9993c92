// What study/mpi.cpp asks of MPI, behind an interface: the module
// deconflict_mpi.so (study/mpi/transport.cpp, the one file that includes
// <mpi.h>) implements it, so the program links no MPI library and loads one
// only under an MPI launcher. Not part of the library's interface: use
// mpi::World (study/mpi.hpp).
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace deconflict::mpi {

// MPI initialised (by its maker) for the calling thread, and finalised when
// destroyed. The collective calls must be made by every rank in the same order.
class Transport {
 public:
  virtual ~Transport() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual long long min(long long value) const = 0;
  virtual long long max(long long value) const = 0;
  virtual std::vector<long long> sum(const std::vector<long long>& values) const = 0;
  virtual void send(int to, const std::string& bytes) const = 0;
  virtual std::string receive(int from) const = 0;
};

// The module's entry point (extern "C", looked up by name): initialises MPI.
using TransportOpenFunction = std::unique_ptr<Transport>();
inline constexpr const char* kTransportOpenSymbol = "deconflict_mpi_open";

}  // namespace deconflict::mpi
