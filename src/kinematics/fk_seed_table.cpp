#include "graspmap/kinematics/fk_seed_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "graspmap/core/error.hpp"
#include "graspmap/core/parallel_for.hpp"
#include "graspmap/core/random.hpp"

namespace graspmap {

namespace {
constexpr std::size_t kMaxWanted = 16;
}

FkSeedTable::FkSeedTable(const KinematicChain& chain, FkSeedTableOptions options, int threads)
    : dof_(chain.dof()),
      count_(options.samples),
      cell_(options.cell),
      weight_squared_(options.orientation_weight * options.orientation_weight) {
  if (options.samples == 0 || !(options.cell > 0) || !(options.orientation_weight > 0))
    throw InputError("FK seed table: samples >= 1, positive cell and orientation weight required");
  JointVector lower = chain.lower();
  JointVector upper = chain.upper();
  for (int j = 0; j < dof_; ++j) {
    // Continuous joints are sampled over one turn, as the numeric solver's restarts are.
    if (!std::isfinite(lower[j]) || !std::isfinite(upper[j])) {
      lower[j] = -std::numbers::pi;
      upper[j] = std::numbers::pi;
    }
  }
  std::vector<Frame> frames(count_);
  std::vector<double> joints(count_ * static_cast<std::size_t>(dof_));
  parallel_for(count_, threads, [&](std::size_t i, std::size_t) {
    Rng rng = Rng::stream(options.seed, i);
    JointVector q(dof_);
    for (int j = 0; j < dof_; ++j) q[j] = rng.uniform(lower[j], upper[j]);
    const Eigen::Isometry3d tip = chain.forward(q);
    // A copy: linear() is a block of the 4x4 matrix, whose data() has the 4x4's column stride.
    const Eigen::Matrix3d rotation = tip.linear();
    for (int e = 0; e < 9; ++e) frames[i].rotation[e] = static_cast<float>(rotation.data()[e]);
    for (int e = 0; e < 3; ++e) frames[i].position[e] = static_cast<float>(tip.translation()[e]);
    for (int j = 0; j < dof_; ++j) joints[i * static_cast<std::size_t>(dof_) + j] = q[j];
  });
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Frame& f : frames)
    for (int e = 0; e < 3; ++e) {
      lo[e] = std::min<double>(lo[e], f.position[e]);
      hi[e] = std::max<double>(hi[e], f.position[e]);
    }
  origin_ = lo;
  for (int e = 0; e < 3; ++e) dims_[e] = static_cast<int>(std::floor((hi[e] - lo[e]) / cell_)) + 1;
  const std::size_t cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  // Counting sort by cell: a stable order, so the table is the same for any thread count.
  std::vector<std::size_t> cell_of_entry(count_);
  cell_start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < count_; ++i) {
    const Eigen::Vector3d p(frames[i].position[0], frames[i].position[1], frames[i].position[2]);
    cell_of_entry[i] = cell_of(p, 0, 0, 0);
    ++cell_start_[cell_of_entry[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  std::vector<std::size_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  frames_.resize(count_);
  joints_.resize(joints.size());
  for (std::size_t i = 0; i < count_; ++i) {
    const std::size_t at = fill[cell_of_entry[i]]++;
    frames_[at] = frames[i];
    std::copy_n(joints.begin() + static_cast<std::ptrdiff_t>(i * dof_), dof_,
                joints_.begin() + static_cast<std::ptrdiff_t>(at * dof_));
  }
}

std::size_t FkSeedTable::cell_of(const Eigen::Vector3d& position, int di, int dj, int dk) const {
  const int offset[3] = {di, dj, dk};
  std::size_t index = 0;
  for (int e = 0; e < 3; ++e) {
    const double t = std::floor((position[e] - origin_[e]) / cell_);
    const int c =
        (std::isfinite(t) ? static_cast<int>(std::clamp(t, -2.0, dims_[e] + 1.0)) : -2) + offset[e];
    if (c < 0 || c >= dims_[e]) return std::numeric_limits<std::size_t>::max();
    index = index * static_cast<std::size_t>(dims_[e]) + static_cast<std::size_t>(c);
  }
  return index;
}

void FkSeedTable::scan(std::size_t cell, const Eigen::Isometry3d& target, std::size_t want,
                       std::size_t* best, double* best_score, std::size_t& found) const {
  const Eigen::Matrix3d r = target.linear();  // a copy: contiguous, unlike the block
  const Eigen::Vector3d& p = target.translation();
  for (std::size_t i = cell_start_[cell]; i < cell_start_[cell + 1]; ++i) {
    const Frame& f = frames_[i];
    double trace = 0.0;
    for (int e = 0; e < 9; ++e) trace += r.data()[e] * f.rotation[e];
    const double dx = p.x() - f.position[0], dy = p.y() - f.position[1], dz = p.z() - f.position[2];
    // 3 - trace(Ra^T Rb) = 2 (1 - cos angle), about angle^2 for small angles.
    const double score = dx * dx + dy * dy + dz * dz + weight_squared_ * (3.0 - trace);
    if (found == want && score >= best_score[found - 1]) continue;
    std::size_t at = found < want ? found++ : found - 1;
    while (at > 0 && best_score[at - 1] > score) {
      best_score[at] = best_score[at - 1];
      best[at] = best[at - 1];
      --at;
    }
    best_score[at] = score;
    best[at] = i;
  }
}

std::size_t FkSeedTable::nearest(const Eigen::Isometry3d& target,
                                 std::span<JointVector> out) const {
  const std::size_t want = std::min(out.size(), kMaxWanted);
  if (want == 0) return 0;
  std::size_t best[kMaxWanted];
  double best_score[kMaxWanted];
  std::size_t found = 0;
  const std::size_t own = cell_of(target.translation(), 0, 0, 0);
  if (own != std::numeric_limits<std::size_t>::max())
    scan(own, target, want, best, best_score, found);
  if (found < want) {
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        for (int dk = -1; dk <= 1; ++dk) {
          if (di == 0 && dj == 0 && dk == 0) continue;
          const std::size_t cell = cell_of(target.translation(), di, dj, dk);
          if (cell != std::numeric_limits<std::size_t>::max())
            scan(cell, target, want, best, best_score, found);
        }
  }
  for (std::size_t s = 0; s < found; ++s) {
    out[s].resize(dof_);
    for (int j = 0; j < dof_; ++j)
      out[s][j] = joints_[best[s] * static_cast<std::size_t>(dof_) + j];
  }
  return found;
}

}  // namespace graspmap
