#pragma once
// Boundary polygons of raster regions.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace slipnav::perception::internal {

/// The outer contours of the 4-connected components of `cells` after a morphological closing of
/// `close_cells`, with their holes filled, each traced along cell sides (cell (i, j) covers
/// [i, i+1] × [j, j+1]), counter-clockwise, and simplified by Douglas–Peucker to `tolerance_cells`;
/// largest first, those of fewer than `min_cells` cells left out (the largest is always there);
/// per input cell, the index of its component's contour (−1: left out, or cleared by the closing).
struct Contours {
  std::vector<std::vector<Eigen::Vector2d>> outer;
  std::vector<int> cell_component;
};
Contours OuterContours(const std::vector<Eigen::Vector2i>& cells, int close_cells, double tolerance_cells,
                       std::size_t min_cells);

/// Douglas–Peucker on a closed polygon.
std::vector<Eigen::Vector2d> SimplifyClosed(const std::vector<Eigen::Vector2d>& poly, double tolerance);

/// Signed area of a 2D polygon (positive counter-clockwise).
double SignedArea(const std::vector<Eigen::Vector2d>& poly);

}  // namespace slipnav::perception::internal
