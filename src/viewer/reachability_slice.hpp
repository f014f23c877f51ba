#pragma once

// A plane of a capability map's reachability index as a plot page (`capmap export --plot`): the
// paper's Fig. 5 read as numbers, one cell per voxel of one layer of the grid.

#include <optional>
#include <string>

#include "graspmap/capability/capability_map.hpp"
#include "plot_page.hpp"

namespace graspmap {

struct ReachabilitySlice {
  int axis = 2;              ///< the plane is normal to this axis: 0 x, 1 y, 2 z (horizontal)
  std::optional<double> at;  ///< the plane's coordinate on that axis (m, the arm's base frame);
                             ///< by default through the most reachable voxel
};

/// The voxel layer of `slice` as a heat map of the reachability index (percent of a voxel's
/// sphere points reachable, 0 to 100), the other two axes across and upwards. InputError when
/// the axis is not 0, 1 or 2, the plane lies outside the grid or the map has no reachable voxel
/// to put the default plane through. `map_file` names the map on the page.
PlotPage reachability_slice_plot(const CapabilityMap& map, const ReachabilitySlice& slice,
                                 const std::string& map_file);

}  // namespace graspmap
