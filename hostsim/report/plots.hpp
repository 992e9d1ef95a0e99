#pragma once
// SVG plots of a simulated run.
//
// Trajectory plot: a map of the navigation frame (X north, Y east, metres)
// drawn for humans, north up and east right, at one scale on both axes — the
// SVG's horizontal axis is Y, its vertical axis is X, and SVG y grows
// downwards, so svg_x = left + (Y − y_min)·s and svg_y = top + (x_max − X)·s.
//
// Time plots: stacked panels over one shared time axis [s], each with its own
// y range, e.g. commanded and actual heading [deg] and speed [m/s].
//
// Non-finite input (NaN, ±inf) is skipped, never written: a polyline is broken
// where it occurs, a dot or circle is left out, and the legend says how many
// values were skipped. Output is deterministic: the same input gives the same
// bytes.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "hostsim/report/contour.hpp"

namespace ugv::hostsim::report {

struct Circle {
  double x_m;
  double y_m;
  double r_m;
  std::string label;  // written next to the circle when not empty
};

// Laser hits beyond this many are thinned to exactly this many, evenly spread
// over the input order (every k-th return in time), so the picture keeps the
// spatial spread of the returns and the file stays a few megabytes.
inline constexpr std::size_t kMaxDrawnLaserHits = 20000;

struct TrajectoryPlot {
  std::string title;
  std::vector<Circle> obstacles;                        // the truth (filled grey)
  std::vector<Circle> mapped_obstacles;                 // what the vehicle mapped (outline, another colour)
  std::vector<std::vector<Point>> restricted_contours;  // boundary of restricted areas of the final threat map
  std::vector<Point> laser_hits;      // small dots, thinned to kMaxDrawnLaserHits (the legend says so)
  std::vector<Point> vehicle_path;    // polyline
  std::vector<Point> vt_path;         // the virtual target's path, dashed
  std::vector<Point> waypoints;       // numbered markers, from 1
  double waypoint_proximity_m = 0.7;  // circle around each waypoint
  std::optional<Point> collision;     // a red cross if set
  Point start{0, 0};
};

// Grid spacing [m] from the 1-2-5 series (… 0.5, 1, 2, 5, 10 …) that puts
// 5 to 12 grid lines over `extent_m`.
double choose_grid_spacing_m(double extent_m);

// Throws std::invalid_argument for a negative obstacle radius or a
// waypoint_proximity_m that is negative or not finite.
void write_trajectory_svg(const TrajectoryPlot& plot, std::ostream& out);

struct Series {
  std::string name;
  std::vector<double> t_s;
  std::vector<double> value;
  bool dashed = false;
};

struct TimePlot {
  std::string title;
  std::string y_label;
  std::vector<Series> series;
  // Values shown in [0, 360) on a fixed 0..360 axis; the line is broken where
  // it wraps (359 → 1 ends at the top edge and resumes at the bottom), so a
  // heading passing north is not drawn as a stroke across the panel.
  bool wrap_degrees = false;
};

// Throws std::invalid_argument if a series has different numbers of times and values.
void write_time_plots_svg(const std::string& title, const std::vector<TimePlot>& panels, std::ostream& out);

// The two plots straight to a file; errors as write_svg_file (svg.hpp), naming the path.
void write_trajectory_svg_file(const std::filesystem::path& path, const TrajectoryPlot& plot);
void write_time_plots_svg_file(const std::filesystem::path& path, const std::string& title,
                               const std::vector<TimePlot>& panels);

}  // namespace ugv::hostsim::report
