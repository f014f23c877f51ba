#include "graspmap/core/work_group.hpp"

namespace graspmap {

WorkShare work_share(std::uint64_t count, int rank, int ranks) {
  if (ranks < 1 || rank < 0 || rank >= ranks)
    throw InputError("rank " + std::to_string(rank) + " of " + std::to_string(ranks) +
                     " does not exist");
  const auto n = static_cast<std::uint64_t>(ranks);
  const auto r = static_cast<std::uint64_t>(rank);
  const std::uint64_t base = count / n, extra = count % n;
  // The first `extra` ranks take one item more.
  const std::uint64_t first = r * base + std::min(r, extra);
  return {first, first + base + (r < extra ? 1 : 0)};
}

WorkRound broadcast_round(WorkGroup& group, const WorkRound& round) {
  ByteWriter out;
  out.put(round);
  group.broadcast(out.bytes());
  ByteReader in(out.bytes());
  return in.get<WorkRound>();
}

std::vector<std::uint64_t> broadcast_values(WorkGroup& group, std::vector<std::uint64_t> values) {
  ByteWriter out;
  out.put_all<std::uint64_t>(values);
  group.broadcast(out.bytes());
  ByteReader in(out.bytes());
  return in.get_all<std::uint64_t>();
}

}  // namespace graspmap
