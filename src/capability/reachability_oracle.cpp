#include "graspmap/capability/reachability_oracle.hpp"

namespace graspmap {

namespace {

/// Each query on its own: for oracles whose answers never depend on earlier ones.
class IndependentQueries final : public ReachabilitySession {
 public:
  explicit IndependentQueries(const ReachabilityOracle& oracle) : oracle_(oracle) {}
  bool reachable(const Eigen::Isometry3d& tip_in_base) override {
    return oracle_.reachable(tip_in_base);
  }

 private:
  const ReachabilityOracle& oracle_;
};

}  // namespace

bool ReachabilityOracle::reachable_on_second_look(const Eigen::Isometry3d&) const {
  return false;
}

std::unique_ptr<ReachabilitySession> ReachabilityOracle::session() const {
  return std::make_unique<IndependentQueries>(*this);
}

}  // namespace graspmap
