#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "graspmap/kinematics/kinematic_chain.hpp"

namespace graspmap {

struct FkSeedTableOptions {
  std::size_t samples = 200000;  ///< joint vectors drawn uniformly within the limits
  double cell = 0.1;             ///< m, edge of the position cells the tip frames are filed in
  /// Length converting rotation to position in the frame distance (m/rad), as the numeric IK's.
  double orientation_weight = 0.3;
  std::uint64_t seed = 1;
};

/// Starting points for numeric IK taken from forward kinematics: joint vectors sampled within
/// the limits (sample i from Rng::stream(seed, i), so the table depends only on the chain and
/// the options) filed by the cell of their tip position. `nearest` returns the joint vectors
/// whose tip frames are closest to a target, which puts a descent on the right branch and near
/// the answer where random restarts would need many tries. Immutable, shared between threads.
class FkSeedTable {
 public:
  explicit FkSeedTable(const KinematicChain& chain, FkSeedTableOptions options = {},
                       int threads = 1);

  /// Writes up to out.size() joint vectors, nearest first, whose tip frames are closest to
  /// `target` (position squared + (weight * angle)^2, the angle through 2 (1 - cos)) among the
  /// entries in the target's cell, or its 26 neighbours when that cell holds too few. Returns
  /// how many were written (0 when no sample lies near the target). Does not allocate.
  std::size_t nearest(const Eigen::Isometry3d& target, std::span<JointVector> out) const;

  std::size_t size() const { return count_; }
  int dof() const { return dof_; }

 private:
  struct Frame {
    float rotation[9];  ///< column-major, as Eigen stores it
    float position[3];
  };
  std::size_t cell_of(const Eigen::Vector3d& position, int di, int dj, int dk) const;
  void scan(std::size_t cell, const Eigen::Isometry3d& target, std::size_t want, std::size_t* best,
            double* best_score, std::size_t& found) const;

  int dof_ = 0;
  std::size_t count_ = 0;
  double cell_ = 0.1;
  double weight_squared_ = 0.09;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  int dims_[3] = {0, 0, 0};
  std::vector<std::size_t> cell_start_;  ///< entries of cell c: [cell_start_[c], cell_start_[c+1])
  std::vector<Frame> frames_;            ///< sorted by cell
  std::vector<double> joints_;           ///< dof per entry, same order
};

}  // namespace graspmap
