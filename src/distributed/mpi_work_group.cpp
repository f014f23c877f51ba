#include "graspmap/distributed/mpi_work_group.hpp"

#include <cstdlib>
#include <limits>

#include <mpi.h>

namespace graspmap {

namespace {

void check(int status, const char* call) {
  if (status != MPI_SUCCESS) throw Error(std::string("MPI call ") + call + " failed");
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
  check(MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
  bytes.resize(size);
  check(MPI_Bcast(bytes.data(), as_count(size), MPI_BYTE, 0, MPI_COMM_WORLD), "MPI_Bcast");
  ++traffic_.broadcasts;
  traffic_.broadcast_bytes += size;
}

std::vector<std::vector<std::uint8_t>> MpiWorkGroup::gather(
    const std::vector<std::uint8_t>& bytes) {
  const std::uint64_t mine = bytes.size();
  std::vector<std::uint64_t> sizes(rank_ == 0 ? static_cast<std::size_t>(size_) : 0);
  check(MPI_Gather(&mine, 1, MPI_UINT64_T, sizes.data(), 1, MPI_UINT64_T, 0, MPI_COMM_WORLD),
        "MPI_Gather");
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
  check(MPI_Gatherv(bytes.data(), as_count(mine), MPI_BYTE, all.data(), counts.data(),
                    offsets.data(), MPI_BYTE, 0, MPI_COMM_WORLD),
        "MPI_Gatherv");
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
