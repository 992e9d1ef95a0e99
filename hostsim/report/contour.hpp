#pragma once
// Level lines of a scalar field over the navigation frame (X north, Y east,
// metres), e.g. the boundary of the restricted areas of a threat exposure map.
//
// Marching squares: f is sampled on the vertices of a regular grid covering
// the box; the level line crosses a cell edge where the samples lie on
// opposite sides of the level (a sample equal to the level counts as inside,
// f >= level) at the linearly interpolated position. A cell whose diagonal
// corners alternate (a saddle) is resolved by f at the cell's centre: if the
// centre is inside, the two inside corners are joined through the cell.
// The pieces are joined into polylines; a level set that closes inside the box
// comes back as a closed loop, one whose first point is repeated as its last.
// A line that leaves the box is cut at the box edge and comes back open.
#include <cstddef>
#include <functional>
#include <vector>

namespace ugv::hostsim::report {

struct Point {
  double x_m;  // north
  double y_m;  // east
};

struct Box {
  double x_min;  // north extent, metres
  double x_max;
  double y_min;  // east extent, metres
  double y_max;
};

// At most this many cells: f is called once per vertex (and per saddle cell); a
// plot needs far fewer; a request beyond it is a mistake in the caller's units.
inline constexpr std::size_t kMaxContourCells = 1'000'000;

// The level lines of f at `level`, sampled with square cells of about cell_m
// (adjusted so a whole number of cells covers the box exactly). Lines come in a
// deterministic order: by the grid edge where each one is first met.
//
// Throws std::invalid_argument for a box that is empty or not finite, a cell
// size that is not finite and > 0, a grid over kMaxContourCells (checked before
// f is called), or f returning NaN or ±inf (naming where).
std::vector<std::vector<Point>> contour_lines(const std::function<double(double x, double y)>& f, double level, Box box,
                                              double cell_m);

// True if the polyline is a closed loop (its first and last points are equal).
bool is_closed(const std::vector<Point>& line);

}  // namespace ugv::hostsim::report
