#include "graspmap/capability/reachability_sphere_map.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <sstream>

#include "graspmap/capability/sphere_sampling.hpp"
#include "graspmap/core/error.hpp"

namespace graspmap {

void MapSettings::validate() const {
  if (!(voxel_edge >= 0.005 && voxel_edge <= 1.0))
    throw InputError("voxel edge must be within [0.005, 1] m, got " + std::to_string(voxel_edge));
  if (points < 1 || points > 100000)
    throw InputError("points per sphere must be within [1, 100000], got " + std::to_string(points));
  if (rolls < 1 || rolls > 360)
    throw InputError("rolls must be within [1, 360], got " + std::to_string(rolls));
  if (margin_voxels < 0 || margin_voxels > 100)
    throw InputError("margin must be within [0, 100] voxels");
}

MapHeader MapHeader::for_oracle(const ReachabilityOracle& oracle, const MapSettings& settings) {
  settings.validate();
  MapHeader header;
  header.arm = oracle.description();
  header.reach = oracle.reach();
  if (!(header.reach.radius > 0.0) || !header.reach.center.allFinite())
    throw InputError("the arm's reach sphere is empty or not finite");
  header.grid = VoxelGrid::enclosing_cube(
      header.reach.center, header.reach.radius + settings.margin_voxels * settings.voxel_edge,
      settings.voxel_edge);
  header.points = settings.points;
  header.rolls = settings.rolls;
  header.tcp_convention = tcp_convention_text();
  return header;
}

std::string MapHeader::difference(const MapHeader& other) const {
  std::ostringstream out;
  auto differs = [&](const std::string& what, const auto& mine, const auto& theirs) {
    if (!(mine == theirs))
      out << (out.tellp() > 0 ? "; " : "") << what << " " << mine << " vs " << theirs;
  };
  differs("arm", arm.arm, other.arm.arm);
  differs("base link", arm.base_link, other.arm.base_link);
  differs("tip link", arm.tip_link, other.arm.tip_link);
  differs("arm model hash", arm.model_hash, other.arm.model_hash);
  differs("solver", arm.solver, other.arm.solver);
  differs("voxel edge", grid.edge(), other.grid.edge());
  differs("points", points, other.points);
  differs("rolls", rolls, other.rolls);
  differs("tcp convention", tcp_convention, other.tcp_convention);
  if (!(grid == other.grid)) out << (out.tellp() > 0 ? "; " : "") << "voxel grid differs";
  return out.str();
}

ReachabilitySphereMap::ReachabilitySphereMap(MapHeader header)
    : header_(std::move(header)),
      directions_(golden_spiral_directions(header_.points)),
      words_per_voxel_((static_cast<std::size_t>(header_.points) + 63) / 64),
      status_(header_.grid.size(), static_cast<std::uint8_t>(Status::pending)),
      bits_(header_.grid.size() * words_per_voxel_, 0) {}

bool ReachabilitySphereMap::complete() const {
  return count(Status::pending) == 0;
}

std::size_t ReachabilitySphereMap::count(Status wanted) const {
  std::size_t n = 0;
  for (auto s : status_) n += s == static_cast<std::uint8_t>(wanted);
  return n;
}

int ReachabilitySphereMap::reachable_count(std::size_t voxel) const {
  int n = 0;
  for (std::uint64_t word : bitset(voxel)) n += std::popcount(word);
  return n;
}

std::vector<std::uint8_t> ReachabilitySphereMap::reachable_mask(std::size_t voxel) const {
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(header_.points));
  for (int i = 0; i < header_.points; ++i)
    mask[static_cast<std::size_t>(i)] = point_reachable(voxel, i);
  return mask;
}

void ReachabilitySphereMap::set_sampled(std::size_t voxel, std::span<const std::uint64_t> bits) {
  std::copy(bits.begin(), bits.end(),
            bits_.begin() + static_cast<std::ptrdiff_t>(voxel * words_per_voxel_));
  status_[voxel] = static_cast<std::uint8_t>(Status::sampled);
}

void ReachabilitySphereMap::set_outside_reach(std::size_t voxel) {
  status_[voxel] = static_cast<std::uint8_t>(Status::outside_reach);
}

void ReachabilitySphereMap::restore(std::vector<std::uint8_t> status,
                                    std::vector<std::uint64_t> bits) {
  if (status.size() != status_.size() || bits.size() != bits_.size())
    throw InputError("reachability data does not match the voxel grid and point count");
  for (auto s : status)
    if (s > static_cast<std::uint8_t>(Status::outside_reach))
      throw InputError("invalid voxel status " + std::to_string(s));
  // Bits past the last point must be clear, else counts would be wrong; voxels not sampled have
  // no reachable point.
  const std::size_t used_in_last = static_cast<std::size_t>(header_.points) % 64;
  for (std::size_t v = 0; v < status.size(); ++v) {
    const std::uint64_t* words = bits.data() + v * words_per_voxel_;
    if (used_in_last != 0 && (words[words_per_voxel_ - 1] >> used_in_last) != 0)
      throw InputError("reachability bits set beyond the last sphere point");
    if (status[v] != static_cast<std::uint8_t>(Status::sampled) &&
        std::any_of(words, words + words_per_voxel_, [](std::uint64_t w) { return w != 0; }))
      throw InputError("voxel " + std::to_string(v) + " was not sampled but has reachable points");
  }
  status_ = std::move(status);
  bits_ = std::move(bits);
}

}  // namespace graspmap
