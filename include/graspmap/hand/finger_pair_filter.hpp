#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "graspmap/hand/hand_model.hpp"
#include "graspmap/wrench/contact.hpp"

namespace graspmap {

struct FingerPairFilterOptions {
  double mu = 0.5;                    ///< the pads may push up to atan(mu) off the inward normal
  double position_tolerance = 0.002;  ///< m, the hand configuration's tolerance
  /// Finger postures sampled per finger; every pair of them is one sample of the pair's table.
  int postures_per_finger = 256;
  double distance_bin = 0.005;            ///< m
  double angle_bin = 0.1745329251994330;  ///< rad (10 degrees)
  /// Extra cells of dilation in every dimension, covering the gaps between sampled postures
  /// (measured: tests/hand check that sampled feasible grasps are never rejected).
  int gap_cells = 2;
  std::uint64_t seed = 0x70616972;  ///< "pair"
  /// Throws InputError for values out of range.
  void validate() const;
};

/// A kinematic prefilter from the hand model: for every pair of fingers, the set of relative
/// placements of their two contacts that the hand can realise, as a 4-D occupancy table over the
/// pose-invariant pair feature (the centre distance d, the angles of both push directions to the
/// line between the centres, and the angle between the push directions; Drost et al.'s point
/// pair feature). Built once per hand from sampled finger postures, then dilated by the friction
/// cone, the position tolerance and the sampling gaps. A contact set whose pairs fall outside
/// the tables cannot be configured; one inside may still fail (the pairs are tested separately).
/// Immutable after construction and shared between threads.
class FingerPairFilter {
 public:
  FingerPairFilter(const HandModel& hand, FingerPairFilterOptions options = {});

  std::size_t fingers() const { return fingers_; }
  const FingerPairFilterOptions& options() const { return options_; }

  /// contacts[i] touches finger i (outward normals). True when every finger pair's feature is in
  /// its table.
  bool admits(std::span<const Contact> contacts) const;

  /// For drawn contacts and candidate assignments (`orders[k][i]` = the contact finger i touches),
  /// appends to `admitted` the indices k of the orders whose every finger pair is admitted.
  /// Computes each contact pair's feature once for all orders.
  void admitted_orders(std::span<const Contact> contacts,
                       std::span<const std::vector<std::size_t>> orders,
                       std::vector<std::uint16_t>& admitted) const;

  /// Log-likelihood of the contacts' pair features under the sampled postures (sum over finger
  /// pairs of the log of the smoothed pair-feature density): higher = more like what the hand
  /// does. Used to rank finger assignments, never to reject.
  double score(std::span<const Contact> contacts) const;

  /// Fraction of the cells of finger pair (i, j)'s table that are admitted (a measure of how
  /// much the filter can reject), i < j.
  double occupancy(std::size_t i, std::size_t j) const;

 private:
  struct Feature {
    double distance, first_angle, second_angle, between;
  };
  static constexpr std::size_t kMaxFingers = 6;
  static constexpr double kDensityDistanceBin = 0.01;
  static constexpr std::size_t kDensityAngleCells = 9;
  static constexpr double kFloorScore = -30.0;

  std::size_t pair_index(std::size_t i, std::size_t j) const;
  std::size_t cell(const Feature& feature) const;  ///< index in a pair table, or npos
  static Feature feature(const Eigen::Vector3d& center_i, const Eigen::Vector3d& push_i,
                         const Eigen::Vector3d& center_j, const Eigen::Vector3d& push_j);
  void require_contact_count(std::span<const Contact> contacts) const;  ///< else InputError
  std::size_t density_cell(const Feature& feature) const;
  void smooth(std::vector<float>& table) const;
  double pair_score(std::size_t i, std::size_t j, const Contact& on_i, const Contact& on_j) const;
  bool pair_admitted(std::size_t i, std::size_t j, const Contact& on_i, const Contact& on_j) const;
  void build(const HandModel& hand);
  void dilate(std::vector<std::uint8_t>& table) const;

  FingerPairFilterOptions options_;
  std::size_t fingers_ = 0;
  std::array<double, kMaxFingers> radius_{};
  std::size_t distance_cells_ = 0;
  std::size_t angle_cells_ = 0;
  std::vector<std::vector<std::uint8_t>> tables_;  ///< per finger pair i < j, lexicographic
  std::size_t density_distance_cells_ = 0;
  std::vector<std::vector<float>> densities_;  ///< log densities, coarse cells, same pairs
};

}  // namespace graspmap
