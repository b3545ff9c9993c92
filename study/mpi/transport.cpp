// The MPI transport (study/mpi_transport.hpp): the module deconflict_mpi.so,
// the one file that includes <mpi.h>. It links MPI and no deconflict library.
#include "study/mpi_transport.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <thread>

namespace deconflict::mpi {

namespace {

constexpr int kTagGo = 1;    // the receiver is ready: the sender may go on
constexpr int kTagSize = 2;  // the byte count, then the bytes
constexpr int kTagData = 3;
constexpr std::size_t kPiece = std::size_t{1} << 30;

// Waits for a request, sleeping between polls (50 us at first, at most 2 ms)
// instead of spinning in MPI's progress loop as the blocking calls do.
void wait(MPI_Request& request) {
  auto pause = std::chrono::microseconds(50);
  for (;;) {
    int done = 0;
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done != 0) return;
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(2000));
  }
}

long long reduce(long long value, MPI_Op op) {
  long long result = 0;
  MPI_Request request = MPI_REQUEST_NULL;
  MPI_Iallreduce(&value, &result, 1, MPI_LONG_LONG, op, MPI_COMM_WORLD, &request);
  wait(request);
  return result;
}

class MpiTransport final : public Transport {
 public:
  MpiTransport() {
    // Only this thread calls MPI; the runs' TBB threads never do.
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiTransport() override { MPI_Finalize(); }
  MpiTransport(const MpiTransport&) = delete;
  MpiTransport& operator=(const MpiTransport&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  long long min(long long value) const override { return reduce(value, MPI_MIN); }
  long long max(long long value) const override { return reduce(value, MPI_MAX); }

  std::vector<long long> sum(const std::vector<long long>& values) const override {
    std::vector<long long> result(values.size(), 0);
    MPI_Request request = MPI_REQUEST_NULL;
    MPI_Iallreduce(values.data(), result.data(), static_cast<int>(values.size()), MPI_LONG_LONG, MPI_SUM,
                   MPI_COMM_WORLD, &request);
    wait(request);
    return result;
  }

  // The sender waits (sleeping) for the receiver's go, so the blocking sends
  // of the bytes below only ever wait for a receiver that is there.
  void send(int to, const std::string& bytes) const override {
    char go = 0;
    MPI_Request request = MPI_REQUEST_NULL;
    MPI_Irecv(&go, 1, MPI_CHAR, to, kTagGo, MPI_COMM_WORLD, &request);
    wait(request);
    const auto size = static_cast<std::uint64_t>(bytes.size());
    MPI_Send(&size, 1, MPI_UINT64_T, to, kTagSize, MPI_COMM_WORLD);
    for (std::size_t at = 0; at < bytes.size(); at += kPiece) {
      const std::size_t n = std::min(kPiece, bytes.size() - at);
      MPI_Send(bytes.data() + at, static_cast<int>(n), MPI_BYTE, to, kTagData, MPI_COMM_WORLD);
    }
  }

  std::string receive(int from) const override {
    const char go = 1;
    MPI_Send(&go, 1, MPI_CHAR, from, kTagGo, MPI_COMM_WORLD);
    std::uint64_t size = 0;
    MPI_Recv(&size, 1, MPI_UINT64_T, from, kTagSize, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    std::string bytes(static_cast<std::size_t>(size), '\0');
    for (std::size_t at = 0; at < bytes.size(); at += kPiece) {
      const std::size_t n = std::min(kPiece, bytes.size() - at);
      MPI_Recv(bytes.data() + at, static_cast<int>(n), MPI_BYTE, from, kTagData, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
    return bytes;
  }

 private:
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace

}  // namespace deconflict::mpi

// The module's one entry point; everything else in it is hidden.
extern "C" __attribute__((visibility("default"))) std::unique_ptr<deconflict::mpi::Transport> deconflict_mpi_open() {
  return std::make_unique<deconflict::mpi::MpiTransport>();
}
