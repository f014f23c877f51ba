#pragma once

// A WorkGroup of N ranks that are threads of the test process: the distributed builds' logic
// (shares, gathering in rank order, the coordinator's checkpoints) tested without MPI, so also
// in the sanitizer build. Each collective call is two barrier phases over shared slots.

#include <barrier>
#include <functional>
#include <thread>
#include <vector>

#include "graspmap/core/work_group.hpp"

namespace graspmap::test {

class ThreadRanks {
 public:
  explicit ThreadRanks(int ranks) : ranks_(ranks), barrier_(ranks), slots_(ranks) {}

  /// Runs body(group) on every rank, each on its own thread, and waits for them all. A body
  /// must not throw on one rank only (the others would wait for it in the barrier).
  void run(const std::function<void(WorkGroup&)>& body) {
    std::vector<std::thread> threads;
    for (int r = 0; r < ranks_; ++r)
      threads.emplace_back([this, r, &body] {
        Rank rank(*this, r);
        body(rank);
      });
    for (std::thread& thread : threads) thread.join();
  }

 private:
  class Rank final : public WorkGroup {
   public:
    Rank(ThreadRanks& shared, int rank) : shared_(shared), rank_(rank) {}
    int rank() const override { return rank_; }
    int size() const override { return shared_.ranks_; }
    void broadcast(std::vector<std::uint8_t>& bytes) override {
      if (rank_ == 0) shared_.broadcast_ = bytes;
      shared_.barrier_.arrive_and_wait();
      if (rank_ != 0) bytes = shared_.broadcast_;
      shared_.barrier_.arrive_and_wait();
    }
    std::vector<std::vector<std::uint8_t>> gather(const std::vector<std::uint8_t>& bytes) override {
      shared_.slots_[static_cast<std::size_t>(rank_)] = bytes;
      shared_.barrier_.arrive_and_wait();
      std::vector<std::vector<std::uint8_t>> all;
      if (rank_ == 0) all = shared_.slots_;
      shared_.barrier_.arrive_and_wait();
      return all;
    }

   private:
    ThreadRanks& shared_;
    int rank_;
  };

  int ranks_;
  std::barrier<> barrier_;
  std::vector<std::uint8_t> broadcast_;
  std::vector<std::vector<std::uint8_t>> slots_;
};

}  // namespace graspmap::test
