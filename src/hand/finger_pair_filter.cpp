#include "graspmap/hand/finger_pair_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"

namespace graspmap {

namespace {
constexpr std::size_t kNoCell = std::numeric_limits<std::size_t>::max();

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
}

/// Sampled fingertip sphere centres and push directions of one finger, palm frame.
struct FingerSamples {
  std::vector<Eigen::Vector3d> centers;
  std::vector<Eigen::Vector3d> pushes;
};

FingerSamples sample_finger(const Finger& finger, int count, Rng& rng) {
  FingerSamples samples;
  samples.centers.reserve(static_cast<std::size_t>(count));
  samples.pushes.reserve(static_cast<std::size_t>(count));
  JointVector q(finger.chain.dof());
  for (int k = 0; k < count; ++k) {
    for (int v = 0; v < q.size(); ++v) {
      const auto [lo, hi] = sampling_range(finger.chain, v);
      // The extremes of the pair features (the largest spans above all) lie on the joint
      // limits, which uniform samples rarely touch: a fifth of the values sit on each limit.
      const double u = rng.uniform();
      q[v] = u < 0.2 ? lo : u < 0.4 ? hi : rng.uniform(lo, hi);
    }
    const Eigen::Isometry3d tip = finger.chain.forward(q);
    samples.centers.push_back(tip * finger.tip.center);
    samples.pushes.push_back((tip.linear() * finger.tip.pointing).normalized());
  }
  return samples;
}

/// Box dilation of a 4-D table along dimension `dim` (extent `extent`, stride `stride`) by
/// `radius(index of the outermost dimension)` cells.
template <typename Radius>
void dilate_dimension(std::vector<std::uint8_t>& table, std::size_t outer_extent,
                      std::size_t extent, std::size_t stride, Radius radius) {
  std::vector<std::uint8_t> line(extent);
  const std::size_t outer_stride = table.size() / outer_extent;
  for (std::size_t base = 0; base < table.size(); ++base) {
    if ((base / stride) % extent != 0) continue;  // visit each line once, from its first cell
    const auto r = static_cast<std::ptrdiff_t>(radius(base / outer_stride));
    for (std::size_t k = 0; k < extent; ++k) line[k] = table[base + k * stride];
    for (std::size_t k = 0; k < extent; ++k) {
      const auto lo = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, std::ptrdiff_t(k) - r));
      const auto hi = std::min(extent - 1, k + static_cast<std::size_t>(r));
      std::uint8_t any = 0;
      for (std::size_t m = lo; m <= hi && !any; ++m) any = line[m];
      table[base + k * stride] = any;
    }
  }
}
}  // namespace

void FingerPairFilterOptions::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw InputError(std::string("finger pair filter: ") + what);
  };
  require(std::isfinite(mu) && mu >= 0.0, "mu must be >= 0");
  require(std::isfinite(position_tolerance) && position_tolerance >= 0.0,
          "position_tolerance must be >= 0");
  require(postures_per_finger >= 1 && postures_per_finger <= 100'000,
          "postures_per_finger must be in [1, 100000]");
  require(std::isfinite(distance_bin) && distance_bin >= 1e-4 && distance_bin <= 1.0,
          "distance_bin must be in [0.0001, 1] m");
  require(std::isfinite(angle_bin) && angle_bin >= 0.01 && angle_bin <= std::numbers::pi,
          "angle_bin must be in [0.01, pi] rad");
  require(gap_cells >= 0 && gap_cells <= 100, "gap_cells must be in [0, 100]");
}

FingerPairFilter::FingerPairFilter(const HandModel& hand, FingerPairFilterOptions options)
    : options_(options), fingers_(hand.num_fingers()) {
  options_.validate();
  if (fingers_ < 2 || fingers_ > kMaxFingers)
    throw InputError("finger pair filter: hands of 2 to " + std::to_string(kMaxFingers) +
                     " fingers are supported, this one has " + std::to_string(fingers_));
  build(hand);
}

std::size_t FingerPairFilter::pair_index(std::size_t i, std::size_t j) const {
  // Lexicographic index of (i, j), i < j, among the fingers' pairs.
  return i * fingers_ - i * (i + 1) / 2 + (j - i - 1);
}

FingerPairFilter::Feature FingerPairFilter::feature(const Eigen::Vector3d& center_i,
                                                    const Eigen::Vector3d& push_i,
                                                    const Eigen::Vector3d& center_j,
                                                    const Eigen::Vector3d& push_j) {
  const Eigen::Vector3d line = center_j - center_i;
  const double distance = line.norm();
  // Coincident centres: no line direction; any angle is as good as another.
  const Eigen::Vector3d u = distance > 1e-12 ? Eigen::Vector3d(line / distance) : push_i;
  return {distance, angle_between(push_i, u), angle_between(push_j, u),
          angle_between(push_i, push_j)};
}

std::size_t FingerPairFilter::cell(const Feature& f) const {
  if (!(f.distance >= 0.0)) return kNoCell;
  const auto d = static_cast<std::size_t>(f.distance / options_.distance_bin);
  if (d >= distance_cells_) return kNoCell;
  auto angle_cell = [&](double angle) {
    return std::min(angle_cells_ - 1,
                    static_cast<std::size_t>(std::max(0.0, angle) / options_.angle_bin));
  };
  return ((d * angle_cells_ + angle_cell(f.first_angle)) * angle_cells_ +
          angle_cell(f.second_angle)) *
             angle_cells_ +
         angle_cell(f.between);
}

void FingerPairFilter::build(const HandModel& hand) {
  Rng rng(options_.seed);
  std::vector<FingerSamples> samples;
  for (std::size_t f = 0; f < fingers_; ++f) {
    radius_[f] = hand.fingers()[f].tip.radius;
    samples.push_back(sample_finger(hand.fingers()[f], options_.postures_per_finger, rng));
  }
  const double farthest = hand.max_contact_span();
  angle_cells_ = static_cast<std::size_t>(std::ceil(std::numbers::pi / options_.angle_bin));
  const int distance_reach =
      static_cast<int>(std::ceil(2.0 * options_.position_tolerance / options_.distance_bin)) +
      options_.gap_cells;
  distance_cells_ = static_cast<std::size_t>(std::ceil(farthest / options_.distance_bin)) +
                    static_cast<std::size_t>(distance_reach) + 1;
  const std::size_t table_size = distance_cells_ * angle_cells_ * angle_cells_ * angle_cells_;

  tables_.assign(fingers_ * (fingers_ - 1) / 2, std::vector<std::uint8_t>(table_size, 0));
  density_distance_cells_ = static_cast<std::size_t>(std::ceil(farthest / kDensityDistanceBin)) + 1;
  densities_.assign(fingers_ * (fingers_ - 1) / 2,
                    std::vector<float>(density_distance_cells_ * kDensityAngleCells *
                                           kDensityAngleCells * kDensityAngleCells,
                                       0.0f));
  for (std::size_t i = 0; i < fingers_; ++i)
    for (std::size_t j = i + 1; j < fingers_; ++j) {
      auto& table = tables_[pair_index(i, j)];
      const FingerSamples& a = samples[i];
      const FingerSamples& b = samples[j];
      for (std::size_t p = 0; p < a.centers.size(); ++p)
        for (std::size_t q = 0; q < b.centers.size(); ++q) {
          const std::size_t c = cell(feature(a.centers[p], a.pushes[p], b.centers[q], b.pushes[q]));
          if (c != kNoCell) table[c] = 1;
        }
      dilate(table);
      auto& density = densities_[pair_index(i, j)];
      for (std::size_t p = 0; p < a.centers.size(); ++p)
        for (std::size_t q = 0; q < b.centers.size(); ++q) {
          const std::size_t c =
              density_cell(feature(a.centers[p], a.pushes[p], b.centers[q], b.pushes[q]));
          if (c != kNoCell) density[c] += 1.0f;
        }
      smooth(density);
      const double total = static_cast<double>(a.centers.size() * b.centers.size());
      for (float& value : density) value = static_cast<float>(std::log((value + 0.01) / total));
    }
}

std::size_t FingerPairFilter::density_cell(const Feature& f) const {
  if (!(f.distance >= 0.0)) return kNoCell;
  const auto d = static_cast<std::size_t>(f.distance / kDensityDistanceBin);
  if (d >= density_distance_cells_) return kNoCell;
  auto angle_cell = [&](double angle) {
    return std::min(kDensityAngleCells - 1,
                    static_cast<std::size_t>(std::max(0.0, angle) / std::numbers::pi *
                                             static_cast<double>(kDensityAngleCells)));
  };
  return ((d * kDensityAngleCells + angle_cell(f.first_angle)) * kDensityAngleCells +
          angle_cell(f.second_angle)) *
             kDensityAngleCells +
         angle_cell(f.between);
}

void FingerPairFilter::smooth(std::vector<float>& table) const {
  // Separable box blur of radius 1 cell: neighbouring cells share their samples.
  const std::size_t n = kDensityAngleCells;
  const std::size_t extents[4] = {density_distance_cells_, n, n, n};
  const std::size_t strides[4] = {n * n * n, n * n, n, 1};
  std::vector<float> copy;
  for (int dim = 0; dim < 4; ++dim) {
    copy = table;
    for (std::size_t c = 0; c < table.size(); ++c) {
      const std::size_t k = (c / strides[dim]) % extents[dim];
      float sum = copy[c];
      if (k > 0) sum += copy[c - strides[dim]];
      if (k + 1 < extents[dim]) sum += copy[c + strides[dim]];
      table[c] = sum / 3.0f;
    }
  }
}

double FingerPairFilter::pair_score(std::size_t i, std::size_t j, const Contact& on_i,
                                    const Contact& on_j) const {
  const Eigen::Vector3d ci = on_i.point + radius_[i] * on_i.normal;
  const Eigen::Vector3d cj = on_j.point + radius_[j] * on_j.normal;
  const std::size_t c = density_cell(feature(ci, -on_i.normal, cj, -on_j.normal));
  return c == kNoCell ? kFloorScore : densities_[pair_index(i, j)][c];
}

double FingerPairFilter::score(std::span<const Contact> contacts) const {
  require_contact_count(contacts);
  double sum = 0.0;
  for (std::size_t i = 0; i < fingers_; ++i)
    for (std::size_t j = i + 1; j < fingers_; ++j)
      sum += pair_score(i, j, contacts[i], contacts[j]);
  return sum;
}

void FingerPairFilter::dilate(std::vector<std::uint8_t>& table) const {
  const double cone = std::atan(options_.mu);
  const double tolerance = options_.position_tolerance;
  const std::size_t n = angle_cells_;
  auto cells = [&](double angle) {
    return static_cast<std::size_t>(std::ceil(angle / options_.angle_bin)) +
           static_cast<std::size_t>(options_.gap_cells);
  };
  // The line between the realised centres turns by at most asin(2 tol / d) from the line between
  // the targets (each centre within tol of its target), so the angles to it move by the cone
  // plus that; rows of short distances use their smallest possible distance.
  auto line_cells = [&](std::size_t distance_row) {
    const double shortest = static_cast<double>(distance_row) * options_.distance_bin -
                            2.0 * tolerance - options_.distance_bin;
    const double turn =
        shortest > 2.0 * tolerance ? std::asin(2.0 * tolerance / shortest) : std::numbers::pi / 2.0;
    return cells(cone + turn);
  };
  const std::size_t rows = distance_cells_;
  dilate_dimension(table, rows, n, 1, [&](std::size_t) { return cells(2.0 * cone); });
  dilate_dimension(table, rows, n, n, line_cells);
  dilate_dimension(table, rows, n, n * n, line_cells);
  const std::size_t distance_reach =
      static_cast<std::size_t>(std::ceil(2.0 * tolerance / options_.distance_bin)) +
      static_cast<std::size_t>(options_.gap_cells);
  dilate_dimension(table, 1, rows, n * n * n, [&](std::size_t) { return distance_reach; });
}

void FingerPairFilter::require_contact_count(std::span<const Contact> contacts) const {
  if (contacts.size() != fingers_)
    throw InputError("finger pair filter: " + std::to_string(contacts.size()) + " contacts for " +
                     std::to_string(fingers_) + " fingers");
}

bool FingerPairFilter::admits(std::span<const Contact> contacts) const {
  require_contact_count(contacts);
  for (std::size_t i = 0; i < fingers_; ++i)
    for (std::size_t j = i + 1; j < fingers_; ++j)
      if (!pair_admitted(i, j, contacts[i], contacts[j])) return false;
  return true;
}

bool FingerPairFilter::pair_admitted(std::size_t i, std::size_t j, const Contact& on_i,
                                     const Contact& on_j) const {
  // The fingertip sphere centres sit one radius out along the outward normals.
  const Eigen::Vector3d ci = on_i.point + radius_[i] * on_i.normal;
  const Eigen::Vector3d cj = on_j.point + radius_[j] * on_j.normal;
  const std::size_t c = cell(feature(ci, -on_i.normal, cj, -on_j.normal));
  return c != kNoCell && tables_[pair_index(i, j)][c] != 0;
}

void FingerPairFilter::admitted_orders(std::span<const Contact> contacts,
                                       std::span<const std::vector<std::size_t>> orders,
                                       std::vector<std::uint16_t>& admitted) const {
  require_contact_count(contacts);
  // verdict[pair][a][b]: finger pair `pair` admits contact a on its first finger and b on its
  // second; 0 unknown, 1 no, 2 yes. Filled lazily: most orders fail on their first pair.
  std::array<std::array<std::array<std::uint8_t, kMaxFingers>, kMaxFingers>,
             kMaxFingers*(kMaxFingers - 1) / 2>
      verdict{};
  auto admitted_pair = [&](std::size_t i, std::size_t j, std::size_t a, std::size_t b) {
    std::uint8_t& v = verdict[pair_index(i, j)][a][b];
    if (v == 0) v = pair_admitted(i, j, contacts[a], contacts[b]) ? 2 : 1;
    return v == 2;
  };
  for (std::size_t k = 0; k < orders.size(); ++k) {
    const auto& order = orders[k];
    bool ok = true;
    for (std::size_t i = 0; i < fingers_ && ok; ++i)
      for (std::size_t j = i + 1; j < fingers_ && ok; ++j)
        ok = admitted_pair(i, j, order[i], order[j]);
    if (ok) admitted.push_back(static_cast<std::uint16_t>(k));
  }
}

double FingerPairFilter::occupancy(std::size_t i, std::size_t j) const {
  if (i >= j || j >= fingers_) throw InputError("finger pair filter: need i < j < fingers");
  const auto& table = tables_[pair_index(i, j)];
  const auto filled = std::count(table.begin(), table.end(), std::uint8_t{1});
  return static_cast<double>(filled) / static_cast<double>(table.size());
}

}  // namespace graspmap
