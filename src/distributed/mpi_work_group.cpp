#include "graspmap/distributed/mpi_work_group.hpp"

#include <chrono>
#include <cstdlib>
#include <limits>
#include <thread>

#include <mpi.h>

namespace graspmap {

namespace {

void check(int status, const char* call) {
  if (status != MPI_SUCCESS) throw Error(std::string("MPI call ") + call + " failed");
}

/// Waits for a non-blocking collective by testing it every half millisecond instead of MPI's
/// busy polling: a rank that finished its share early would otherwise spin on a core that the
/// other ranks' threads need (measured: 2 ranks x 1 thread used 15 % more CPU time than one
/// process for the same grasp map), for a latency of at most that half millisecond per call.
void wait(MPI_Request& request, const char* call) {
  for (int done = 0;;) {
    check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), call);
    if (done) return;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

int as_count(std::uint64_t bytes) {
  if (bytes > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
    throw Error("a message between ranks exceeds 2 GiB");
  return static_cast<int>(bytes);
}

}  // namespace

bool launched_by_mpi() {
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(variable) != nullptr) return true;
  return false;
}

MpiWorkGroup::MpiWorkGroup() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised) throw Error("MPI is already initialised in this process");
  int provided = 0;
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  // Errors come back as codes (turned into exceptions), not as MPI's own abort.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiWorkGroup::~MpiWorkGroup() {
  MPI_Finalize();
}

void MpiWorkGroup::broadcast(std::vector<std::uint8_t>& bytes) {
  std::uint64_t size = bytes.size();
  MPI_Request request;
  check(MPI_Ibcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD, &request), "MPI_Ibcast");
  wait(request, "MPI_Ibcast");
  bytes.resize(size);
  check(MPI_Ibcast(bytes.data(), as_count(size), MPI_BYTE, 0, MPI_COMM_WORLD, &request),
        "MPI_Ibcast");
  wait(request, "MPI_Ibcast");
  ++traffic_.broadcasts;
  traffic_.broadcast_bytes += size;
}

std::vector<std::vector<std::uint8_t>> MpiWorkGroup::gather(
    const std::vector<std::uint8_t>& bytes) {
  const std::uint64_t mine = bytes.size();
  std::vector<std::uint64_t> sizes(rank_ == 0 ? static_cast<std::size_t>(size_) : 0);
  MPI_Request request;
  check(MPI_Igather(&mine, 1, MPI_UINT64_T, sizes.data(), 1, MPI_UINT64_T, 0, MPI_COMM_WORLD,
                    &request),
        "MPI_Igather");
  wait(request, "MPI_Igather");
  std::vector<int> counts, offsets;
  std::vector<std::uint8_t> all;
  if (rank_ == 0) {
    std::uint64_t total = 0;
    for (const std::uint64_t size : sizes) {
      counts.push_back(as_count(size));
      offsets.push_back(as_count(total));
      total += size;
    }
    all.resize(total);
    ++traffic_.gathers;
    traffic_.gathered_bytes += total;
  }
  check(MPI_Igatherv(bytes.data(), as_count(mine), MPI_BYTE, all.data(), counts.data(),
                     offsets.data(), MPI_BYTE, 0, MPI_COMM_WORLD, &request),
        "MPI_Igatherv");
  wait(request, "MPI_Igatherv");
  std::vector<std::vector<std::uint8_t>> parts;
  for (std::size_t r = 0; r < counts.size(); ++r)
    parts.emplace_back(all.begin() + offsets[r], all.begin() + offsets[r] + counts[r]);
  return parts;
}

void MpiWorkGroup::abort(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

}  // namespace graspmap
