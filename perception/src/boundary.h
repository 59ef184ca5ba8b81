#pragma once
// Boundary polygons of raster regions.

#include <vector>

#include <Eigen/Core>

namespace slipnav::perception::internal {

/// The outer contour of the largest 4-connected component of `cells` after a morphological closing
/// of `close_cells`, with its holes filled, traced along cell sides (cell (i, j) covers
/// [i, i+1] × [j, j+1]), counter-clockwise, and simplified by Douglas–Peucker to `tolerance_cells`.
/// Empty when there are no cells.
std::vector<Eigen::Vector2d> OuterContour(const std::vector<Eigen::Vector2i>& cells, int close_cells,
                                          double tolerance_cells);

/// Douglas–Peucker on a closed polygon.
std::vector<Eigen::Vector2d> SimplifyClosed(const std::vector<Eigen::Vector2d>& poly, double tolerance);

/// Signed area of a 2D polygon (positive counter-clockwise).
double SignedArea(const std::vector<Eigen::Vector2d>& poly);

}  // namespace slipnav::perception::internal
