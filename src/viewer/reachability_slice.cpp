#include "reachability_slice.hpp"

#include <array>
#include <cmath>

#include "graspmap/core/error.hpp"
#include "html_text.hpp"
#include "svg_plot.hpp"

namespace graspmap {

namespace {

constexpr std::array<const char*, 3> kAxisNames = {"x", "y", "z"};

// Tick labels on about eight of `count` cells: every step-th, and none between.
std::vector<std::string> sparse_labels(const VoxelGrid& grid, int axis, int count) {
  const int step = std::max(1, count / 8);
  std::vector<std::string> labels(static_cast<std::size_t>(count));
  for (int i = 0; i < count; i += step)
    labels[static_cast<std::size_t>(i)] =
        display_number(grid.origin()[axis] + (i + 0.5) * grid.edge());
  return labels;
}

}  // namespace

PlotPage reachability_slice_plot(const CapabilityMap& map, const ReachabilitySlice& slice,
                                 const std::string& map_file) {
  if (slice.axis < 0 || slice.axis > 2)
    throw InputError("slice axis " + std::to_string(slice.axis) + " is not 0 (x), 1 (y) or 2 (z)");
  const VoxelGrid& grid = map.grid();
  const int normal = slice.axis;
  const char* normal_name = kAxisNames[static_cast<std::size_t>(normal)];
  const double low = grid.origin()[normal];
  const double high = low + grid.edge() * grid.dims()[static_cast<std::size_t>(normal)];
  int layer = 0;
  if (slice.at) {
    const double at = *slice.at;
    if (!(at >= low && at < high))
      throw InputError("the slice " + std::string(normal_name) + " = " + display_number(at) +
                       " m is outside the map's " + normal_name + " range [" + display_number(low) +
                       ", " + display_number(high) + ") m");
    layer = static_cast<int>(std::floor((at - low) / grid.edge()));
  } else {
    const std::int64_t best = map.most_reachable_voxel();
    if (best < 0 || map.reachability_index(static_cast<std::size_t>(best)) <= 0.0f)
      throw InputError(map_file + ": the map has no reachable voxel to slice through");
    layer = grid.cell(static_cast<std::size_t>(best))[static_cast<std::size_t>(normal)];
  }
  // Across: the first of the other two axes; upwards: the second (z upwards when it is one).
  const int across = normal == 0 ? 1 : 0;
  const int upwards = normal == 2 ? 1 : 2;
  const int columns = grid.dims()[static_cast<std::size_t>(across)];
  const int rows = grid.dims()[static_cast<std::size_t>(upwards)];
  const double plane = low + (layer + 0.5) * grid.edge();

  HeatMap heat;
  heat.title = "Reachability index in the plane " + std::string(normal_name) + " = " +
               display_number(plane) + " m";
  heat.x_label =
      std::string(kAxisNames[static_cast<std::size_t>(across)]) + " in the arm's base frame (m)";
  heat.y_label =
      std::string(kAxisNames[static_cast<std::size_t>(upwards)]) + " in the arm's base frame (m)";
  heat.value_label = "reachability index (% of sphere points reachable)";
  heat.scale = ColourScale{0.0, 100.0};
  heat.column_labels = sparse_labels(grid, across, columns);
  const std::vector<std::string> up_labels = sparse_labels(grid, upwards, rows);
  for (int r = rows - 1; r >= 0; --r) {
    heat.row_labels.push_back(up_labels[static_cast<std::size_t>(r)]);
    std::vector<HeatMapCell> row;
    for (int c = 0; c < columns; ++c) {
      std::array<int, 3> cell{};
      cell[static_cast<std::size_t>(normal)] = layer;
      cell[static_cast<std::size_t>(across)] = c;
      cell[static_cast<std::size_t>(upwards)] = r;
      const std::size_t voxel = grid.index(cell);
      const Eigen::Vector3d centre = grid.center(voxel);
      const double index = map.reachability_index(voxel);
      row.push_back({index, "voxel " + std::to_string(voxel),
                     std::string(kAxisNames[static_cast<std::size_t>(across)]) + " " +
                         display_number(centre[across]) + " m, " +
                         kAxisNames[static_cast<std::size_t>(upwards)] + " " +
                         display_number(centre[upwards]) + " m (voxel " + std::to_string(voxel) +
                         "): reachability index " + display_number(index) + " %"});
    }
    heat.cells.push_back(std::move(row));
  }

  const MapHeader& header = map.header();
  PlotPage page;
  page.title = "Reachability index of " + map_file + ": the plane " + normal_name + " = " +
               display_number(plane) + " m";
  page.description =
      "One cell per voxel of the capability map in this plane: the share of the voxel's sphere "
      "points (tool frames pointing at the voxel centre, each at several rolls) the arm reaches, "
      "from 0 % (dark: unreachable or outside the arm's reach) to 100 % (yellow). The paper's "
      "Fig. 5 shows the same map as glyphs; `graspmap view --capmap` shows it in 3-D. Point at "
      "a cell for its voxel and value.";
  page.facts = {{"arm", header.arm.arm + " (" + header.arm.base_link + " to " +
                            header.arm.tip_link + ", " + header.arm.solver + ")"},
                {"voxel edge", display_number(grid.edge()) + " m"},
                {"grid", std::to_string(grid.dims()[0]) + " x " + std::to_string(grid.dims()[1]) +
                             " x " + std::to_string(grid.dims()[2]) + " voxels"},
                {"sphere points x rolls per voxel",
                 std::to_string(header.points) + " x " + std::to_string(header.rolls)},
                {"plane", std::string(normal_name) + " = " + display_number(plane) + " m (layer " +
                              std::to_string(layer + 1) + " of " +
                              std::to_string(grid.dims()[static_cast<std::size_t>(normal)]) + ")"}};
  page.figures = {heat_map_svg(heat)};
  return page;
}

}  // namespace graspmap
