#pragma once

// The processes a map build is spread over: the ranks of an MPI job, or this process alone.
// The interface speaks bytes, so no library module depends on MPI: the MPI implementation lives
// in src/distributed and only the command line links it (README, "Distributed builds").

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "graspmap/core/error.hpp"

namespace graspmap {

/// Bytes a WorkGroup moved, as this rank saw them (for the communication-volume figures).
struct WorkGroupTraffic {
  std::uint64_t broadcasts = 0;
  std::uint64_t broadcast_bytes = 0;  ///< payload of the broadcasts
  std::uint64_t gathers = 0;
  std::uint64_t gathered_bytes = 0;  ///< payload of all ranks' contributions to the gathers
};

/// A group of cooperating processes with a coordinator, rank 0: it decides each round's work,
/// broadcasts it, gathers the results in rank order and alone writes files. Every call is
/// collective: all ranks make the same calls in the same order.
class WorkGroup {
 public:
  virtual ~WorkGroup() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  bool coordinator() const { return rank() == 0; }

  /// Replaces `bytes` on every rank by rank 0's.
  virtual void broadcast(std::vector<std::uint8_t>& bytes) = 0;
  /// Rank 0 gets every rank's bytes, in rank order; the other ranks get nothing.
  virtual std::vector<std::vector<std::uint8_t>> gather(const std::vector<std::uint8_t>& bytes) = 0;

  const WorkGroupTraffic& traffic() const { return traffic_; }

 protected:
  WorkGroupTraffic traffic_;
};

/// This process alone: rank 0 of 1, no messages (the default of every build).
class SingleProcess final : public WorkGroup {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void broadcast(std::vector<std::uint8_t>&) override {}
  std::vector<std::vector<std::uint8_t>> gather(const std::vector<std::uint8_t>& bytes) override {
    return {bytes};
  }
};

/// A rank's contiguous part [first, last) of `count` items split over `ranks` ranks in rank
/// order; the parts' sizes differ by at most one.
struct WorkShare {
  std::uint64_t first = 0;
  std::uint64_t last = 0;
};
WorkShare work_share(std::uint64_t count, int rank, int ranks);

/// Messages between ranks: trivially copyable values in native byte order (the ranks of a job
/// run the same binary, so they agree on the layout).
class ByteWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t at = bytes_.size();
    bytes_.resize(at + sizeof(T));
    std::memcpy(bytes_.data() + at, &value, sizeof(T));
  }
  /// The count, then the values.
  template <class T>
  void put_all(std::span<const T> values) {
    put<std::uint64_t>(values.size());
    for (const T& value : values) put(value);
  }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

/// Reads what a ByteWriter wrote; Error when the message ends early (a broken message, e.g.
/// from ranks running different binaries).
class ByteReader {
 public:
  explicit ByteReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    if (bytes_.size() - at_ < sizeof(T)) throw Error("a message between ranks ended early");
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  template <class T>
  std::vector<T> get_all() {
    const auto count = get<std::uint64_t>();
    if (count > (bytes_.size() - at_) / sizeof(T))
      throw Error("a message between ranks ended early");
    std::vector<T> values(count);
    for (T& value : values) value = get<T>();
    return values;
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t at_ = 0;
};

/// Rank 0's order for the next round of a build: items [first, first + size) of its work list,
/// or the end (finished, or cancelled by a stop request).
struct WorkRound {
  enum Kind : std::uint8_t { run, finished, cancelled };
  Kind kind = run;
  std::uint64_t first = 0;
  std::uint64_t size = 0;
};

/// Rank 0's `round`, on every rank.
WorkRound broadcast_round(WorkGroup& group, const WorkRound& round);

/// Rank 0's `values`, on every rank.
std::vector<std::uint64_t> broadcast_values(WorkGroup& group, std::vector<std::uint64_t> values);

}  // namespace graspmap
