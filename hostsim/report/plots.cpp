// Layout and drawing of the trajectory map and the time plots (conventions in
// plots.hpp: north up, east right, one scale on both map axes, metres and
// seconds). Element groups carry ids ("obstacles", "laser-hits",
// "panel-0-series-1", ...) so a reader of the SVG, or a test, can find them.
#include "hostsim/report/plots.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "hostsim/report/svg.hpp"

namespace ugv::hostsim::report {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Points closer than this on the page add nothing visible; dropping them keeps
// a 1 kHz path of a long run from making a file of tens of megabytes.
constexpr double kPolylineResolutionPx = 0.25;

bool finite(Point p) { return std::isfinite(p.x_m) && std::isfinite(p.y_m); }
bool finite(const Circle& c) { return std::isfinite(c.x_m) && std::isfinite(c.y_m) && std::isfinite(c.r_m); }

// The smallest step of the 1-2-5 series with range / step <= max_intervals.
double nice_step(double range, double max_intervals) {
  if (!std::isfinite(range) || !(range > 0.0)) return 1.0;
  const double decade = std::pow(10.0, std::floor(std::log10(range / max_intervals)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    const double step = m * decade;
    if (range / step <= max_intervals * (1.0 + 1e-9)) return step;
  }
  return 10.0 * decade;
}

// Enough decimals to tell tick labels `step` apart (0.5 → 1, 2 → 0, 0.05 → 2).
int decimals_for(double step) { return std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 6); }

// Multiples of step inside [lo, hi], as k·step with an integer k so a label
// reads "0.3", not "0.30000000000000004" rounded by chance.
std::vector<double> ticks_in(double lo, double hi, double step) {
  std::vector<double> out;
  const double k0 = std::ceil(lo / step - 1e-9);
  const double k1 = std::floor(hi / step + 1e-9);
  for (double k = k0; k <= k1 && out.size() < 1000; k += 1.0) out.push_back(k * step);
  return out;
}

std::string count_text(std::size_t n) { return std::to_string(n); }

// Splits a polyline at non-finite points, counting them.
std::vector<std::vector<Point>> finite_runs(const std::vector<Point>& line, std::size_t& skipped) {
  std::vector<std::vector<Point>> runs(1);
  for (const Point& p : line) {
    if (finite(p)) {
      runs.back().push_back(p);
    } else {
      ++skipped;
      if (!runs.back().empty()) runs.emplace_back();
    }
  }
  if (runs.back().empty()) runs.pop_back();
  return runs;
}

// Keeps the first and last point and every point at least the resolution away
// from the last one kept.
std::vector<SvgPoint> thinned(const std::vector<SvgPoint>& pts) {
  std::vector<SvgPoint> out;
  out.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (out.empty() || i + 1 == pts.size() ||
        std::hypot(pts[i].x - out.back().x, pts[i].y - out.back().y) >= kPolylineResolutionPx) {
      out.push_back(pts[i]);
    }
  }
  return out;
}

void draw_polyline_or_dot(SvgDocument& doc, const std::vector<SvgPoint>& pts, const std::string& colour) {
  const std::vector<SvgPoint> t = thinned(pts);
  if (t.size() >= 2) {
    doc.polyline(t);
  } else if (t.size() == 1) {
    doc.circle(t[0], 1.5, {{"fill", colour}, {"stroke", "none"}});
  }
}

const std::array<const char*, 7> kPalette{"#1565c0", "#d32f2f", "#2e7d32", "#ef6c00", "#6a1b9a", "#00838f", "#5d4037"};

// ---------------------------------------------------------------- trajectory

constexpr double kMapMaxPx = 760.0;  // the longer side of the map
constexpr double kMapMinPx = 260.0;  // the shorter side, widened to this if needed
constexpr double kLeftPx = 80.0;
constexpr double kTopPx = 56.0;
constexpr double kBottomPx = 64.0;
constexpr double kLegendGapPx = 28.0;
constexpr double kLegendWidthPx = 300.0;
constexpr double kLegendRowPx = 22.0;

const char* const kObstacleFill = "#9e9e9e";
const char* const kObstacleStroke = "#616161";
const char* const kMappedColour = "#1565c0";
const char* const kRestrictedColour = "#e65100";
const char* const kLaserColour = "#00897b";
const char* const kPathColour = "#212121";
const char* const kVtColour = "#c2185b";
const char* const kWaypointColour = "#2e7d32";
const char* const kCollisionColour = "#d32f2f";
const char* const kVtDash = "6 4";
const char* const kProximityDash = "3 3";

struct Extent {
  double x_min = kInf, x_max = -kInf, y_min = kInf, y_max = -kInf;
  void add(Point p, double r = 0.0) {
    x_min = std::min(x_min, p.x_m - r);
    x_max = std::max(x_max, p.x_m + r);
    y_min = std::min(y_min, p.y_m - r);
    y_max = std::max(y_max, p.y_m + r);
  }
  bool empty() const { return !(x_max >= x_min); }
};

// The plot's content with non-finite values taken out and counted.
struct CleanTrajectory {
  std::vector<Circle> obstacles;
  std::vector<Circle> mapped;
  std::vector<std::vector<Point>> contours;
  std::vector<Point> hits;  // after thinning
  std::size_t finite_hits = 0;
  Extent hits_extent;  // of all finite hits, so thinning never moves the frame
  std::vector<std::vector<Point>> vehicle;
  std::vector<std::vector<Point>> vt;
  std::vector<std::pair<std::size_t, Point>> waypoints;  // number from 1, position
  std::optional<Point> collision;
  std::optional<Point> start;
  std::size_t skipped = 0;
};

std::vector<Circle> clean_circles(const std::vector<Circle>& in, const char* what, std::size_t& skipped) {
  std::vector<Circle> out;
  for (const Circle& c : in) {
    if (!finite(c)) {
      ++skipped;
      continue;
    }
    if (c.r_m < 0.0) throw std::invalid_argument(std::string("trajectory plot: ") + what + " with a negative radius");
    out.push_back(c);
  }
  return out;
}

CleanTrajectory clean(const TrajectoryPlot& plot) {
  if (!std::isfinite(plot.waypoint_proximity_m) || plot.waypoint_proximity_m < 0.0) {
    throw std::invalid_argument("trajectory plot: waypoint_proximity_m must be finite and >= 0");
  }
  CleanTrajectory c;
  c.obstacles = clean_circles(plot.obstacles, "obstacle", c.skipped);
  c.mapped = clean_circles(plot.mapped_obstacles, "mapped obstacle", c.skipped);
  for (const auto& line : plot.restricted_contours) {
    for (auto& run : finite_runs(line, c.skipped)) c.contours.push_back(std::move(run));
  }
  std::vector<Point> hits;
  hits.reserve(plot.laser_hits.size());
  for (const Point& p : plot.laser_hits) {
    if (finite(p)) {
      hits.push_back(p);
    } else {
      ++c.skipped;
    }
  }
  c.finite_hits = hits.size();
  for (const Point& p : hits) c.hits_extent.add(p);
  if (hits.size() > kMaxDrawnLaserHits) {
    // Index i·n/N for i < N: exactly N dots, spread evenly over the run.
    c.hits.reserve(kMaxDrawnLaserHits);
    const uint64_t n = hits.size();
    for (uint64_t i = 0; i < kMaxDrawnLaserHits; ++i)
      c.hits.push_back(hits[static_cast<std::size_t>(i * n / kMaxDrawnLaserHits)]);
  } else {
    c.hits = std::move(hits);
  }
  c.vehicle = finite_runs(plot.vehicle_path, c.skipped);
  c.vt = finite_runs(plot.vt_path, c.skipped);
  for (std::size_t i = 0; i < plot.waypoints.size(); ++i) {
    if (finite(plot.waypoints[i])) {
      c.waypoints.emplace_back(i + 1, plot.waypoints[i]);
    } else {
      ++c.skipped;
    }
  }
  if (plot.collision) {
    if (finite(*plot.collision)) {
      c.collision = plot.collision;
    } else {
      ++c.skipped;
    }
  }
  if (finite(plot.start)) {
    c.start = plot.start;
  } else {
    ++c.skipped;
  }
  return c;
}

// The map window: the box in NF and where it lands on the page.
struct MapFrame {
  Box box;
  double px_per_m;
  double left_px;
  double top_px;
  double width_px() const { return (box.y_max - box.y_min) * px_per_m; }
  double height_px() const { return (box.x_max - box.x_min) * px_per_m; }
  SvgPoint to_svg(Point p) const {
    return {left_px + (p.y_m - box.y_min) * px_per_m, top_px + (box.x_max - p.x_m) * px_per_m};
  }
};

MapFrame fit_frame(const CleanTrajectory& c, double proximity_m) {
  Extent e;
  for (const Circle& o : c.obstacles) e.add({o.x_m, o.y_m}, o.r_m);
  for (const Circle& o : c.mapped) e.add({o.x_m, o.y_m}, o.r_m);
  for (const auto& line : c.contours) {
    for (const Point& p : line) e.add(p);
  }
  if (!c.hits_extent.empty()) {
    e.add({c.hits_extent.x_min, c.hits_extent.y_min});
    e.add({c.hits_extent.x_max, c.hits_extent.y_max});
  }
  for (const auto& run : c.vehicle) {
    for (const Point& p : run) e.add(p);
  }
  for (const auto& run : c.vt) {
    for (const Point& p : run) e.add(p);
  }
  for (const auto& [n, p] : c.waypoints) e.add(p, proximity_m);
  if (c.collision) e.add(*c.collision);
  if (c.start) e.add(*c.start);
  if (e.empty()) e.add({0.0, 0.0}, 1.0);

  const double extent = std::max(e.x_max - e.x_min, e.y_max - e.y_min);
  const double margin = std::max(0.5, 0.05 * extent);
  Box box{e.x_min - margin, e.x_max + margin, e.y_min - margin, e.y_max + margin};
  const double px_per_m = kMapMaxPx / std::max(box.x_max - box.x_min, box.y_max - box.y_min);
  // A long thin run would give a sliver with no room for its tick labels:
  // widen the short side about its centre (the scale stays the same).
  const double min_m = kMapMinPx / px_per_m;
  if (box.y_max - box.y_min < min_m) {
    const double mid = 0.5 * (box.y_min + box.y_max);
    box.y_min = mid - 0.5 * min_m;
    box.y_max = mid + 0.5 * min_m;
  }
  if (box.x_max - box.x_min < min_m) {
    const double mid = 0.5 * (box.x_min + box.x_max);
    box.x_min = mid - 0.5 * min_m;
    box.x_max = mid + 0.5 * min_m;
  }
  return {box, px_per_m, kLeftPx, kTopPx};
}

std::vector<SvgPoint> to_svg(const MapFrame& frame, const std::vector<Point>& pts) {
  std::vector<SvgPoint> out;
  out.reserve(pts.size());
  for (const Point& p : pts) out.push_back(frame.to_svg(p));
  return out;
}

void draw_grid(SvgDocument& doc, const MapFrame& f, double spacing_m) {
  const int decimals = decimals_for(spacing_m);
  const double left = f.left_px, right = f.left_px + f.width_px();
  const double top = f.top_px, bottom = f.top_px + f.height_px();
  doc.begin_group({{"id", "grid"}, {"stroke", "#e0e0e0"}, {"stroke-width", "1"}});
  for (const double y : ticks_in(f.box.y_min, f.box.y_max, spacing_m)) {
    const double sx = f.to_svg({0.0, y}).x;
    doc.line({sx, top}, {sx, bottom});
  }
  for (const double x : ticks_in(f.box.x_min, f.box.x_max, spacing_m)) {
    const double sy = f.to_svg({x, 0.0}).y;
    doc.line({left, sy}, {right, sy});
  }
  doc.end_group();
  doc.begin_group({{"id", "ticks"}, {"fill", "#424242"}, {"font-size", "11"}});
  for (const double y : ticks_in(f.box.y_min, f.box.y_max, spacing_m)) {
    doc.text({f.to_svg({0.0, y}).x, bottom + 16.0}, format_fixed(y, decimals), {{"text-anchor", "middle"}});
  }
  for (const double x : ticks_in(f.box.x_min, f.box.x_max, spacing_m)) {
    doc.text({left - 6.0, f.to_svg({x, 0.0}).y + 4.0}, format_fixed(x, decimals), {{"text-anchor", "end"}});
  }
  doc.end_group();
}

void draw_cross(SvgDocument& doc, SvgPoint c, double half_px) {
  doc.line({c.x - half_px, c.y - half_px}, {c.x + half_px, c.y + half_px});
  doc.line({c.x - half_px, c.y + half_px}, {c.x + half_px, c.y - half_px});
}

void draw_map(SvgDocument& doc, const MapFrame& f, const CleanTrajectory& c, double proximity_m) {
  const double s = f.px_per_m;
  if (!c.contours.empty()) {
    doc.begin_group(
        {{"id", "restricted-areas"}, {"fill", "none"}, {"stroke", kRestrictedColour}, {"stroke-width", "1.5"}});
    for (const auto& line : c.contours) draw_polyline_or_dot(doc, to_svg(f, line), kRestrictedColour);
    doc.end_group();
  }
  if (!c.obstacles.empty()) {
    doc.begin_group({{"id", "obstacles"}, {"fill", kObstacleFill}, {"stroke", kObstacleStroke}, {"stroke-width", "1"}});
    for (const Circle& o : c.obstacles) doc.circle(f.to_svg({o.x_m, o.y_m}), o.r_m * s);
    doc.end_group();
  }
  if (!c.hits.empty()) {
    doc.begin_group({{"id", "laser-hits"}, {"fill", kLaserColour}, {"fill-opacity", "0.6"}, {"stroke", "none"}});
    for (const Point& p : c.hits) doc.circle(f.to_svg(p), 0.9);
    doc.end_group();
  }
  if (!c.mapped.empty()) {
    doc.begin_group({{"id", "mapped-obstacles"}, {"fill", "none"}, {"stroke", kMappedColour}, {"stroke-width", "1.5"}});
    for (const Circle& o : c.mapped) doc.circle(f.to_svg({o.x_m, o.y_m}), o.r_m * s);
    doc.end_group();
  }
  doc.begin_group({{"id", "obstacle-labels"}, {"fill", "#424242"}, {"font-size", "10"}});
  for (const auto* list : {&c.obstacles, &c.mapped}) {
    for (const Circle& o : *list) {
      if (o.label.empty()) continue;
      const SvgPoint at = f.to_svg({o.x_m, o.y_m});
      doc.text({at.x + o.r_m * s * 0.7071 + 3.0, at.y - o.r_m * s * 0.7071 - 3.0}, o.label);
    }
  }
  doc.end_group();
  if (!c.waypoints.empty()) {
    doc.begin_group({{"id", "waypoint-proximity"},
                     {"fill", "none"},
                     {"stroke", kWaypointColour},
                     {"stroke-width", "1"},
                     {"stroke-dasharray", kProximityDash}});
    for (const auto& [n, p] : c.waypoints) doc.circle(f.to_svg(p), proximity_m * s);
    doc.end_group();
    doc.begin_group({{"id", "waypoints"}, {"fill", kWaypointColour}, {"stroke", "none"}});
    for (const auto& [n, p] : c.waypoints) doc.circle(f.to_svg(p), 3.5);
    doc.end_group();
    doc.begin_group(
        {{"id", "waypoint-numbers"}, {"fill", kWaypointColour}, {"font-size", "12"}, {"font-weight", "bold"}});
    for (const auto& [n, p] : c.waypoints) {
      const SvgPoint at = f.to_svg(p);
      doc.text({at.x + 6.0, at.y - 6.0}, count_text(n));
    }
    doc.end_group();
  }
  if (!c.vt.empty()) {
    doc.begin_group({{"id", "vt-path"},
                     {"fill", "none"},
                     {"stroke", kVtColour},
                     {"stroke-width", "1.5"},
                     {"stroke-dasharray", kVtDash}});
    for (const auto& run : c.vt) draw_polyline_or_dot(doc, to_svg(f, run), kVtColour);
    doc.end_group();
  }
  if (!c.vehicle.empty()) {
    doc.begin_group({{"id", "vehicle-path"},
                     {"fill", "none"},
                     {"stroke", kPathColour},
                     {"stroke-width", "2"},
                     {"stroke-linejoin", "round"}});
    for (const auto& run : c.vehicle) draw_polyline_or_dot(doc, to_svg(f, run), kPathColour);
    doc.end_group();
  }
  if (c.start) {
    doc.begin_group({{"id", "start"}, {"fill", "#ffffff"}, {"stroke", kPathColour}, {"stroke-width", "2"}});
    doc.circle(f.to_svg(*c.start), 5.0);
    doc.end_group();
  }
  if (c.collision) {
    doc.begin_group({{"id", "collision"}, {"stroke", kCollisionColour}, {"stroke-width", "3"}});
    draw_cross(doc, f.to_svg(*c.collision), 7.0);
    doc.end_group();
  }
}

void draw_north_arrow(SvgDocument& doc, double x, double y) {
  doc.begin_group({{"id", "north-arrow"}, {"stroke", "#212121"}, {"fill", "#212121"}, {"stroke-width", "2"}});
  doc.line({x, y + 40.0}, {x, y + 10.0});
  doc.polyline({{x - 6.0, y + 14.0}, {x, y}, {x + 6.0, y + 14.0}, {x - 6.0, y + 14.0}}, {{"stroke-width", "1"}});
  doc.text({x + 10.0, y + 14.0}, "N", {{"stroke", "none"}, {"font-size", "16"}, {"font-weight", "bold"}});
  doc.end_group();
}

// Legend rows: a symbol in the first 28 px, the text after it.
class Legend {
 public:
  Legend(SvgDocument& doc, double x, double y) : doc_(doc), x_(x), y_(y) {}
  SvgPoint symbol_centre() const { return {x_ + 14.0, y_}; }
  void line_sample(const std::string& colour, double width, const char* dash) {
    Attrs a{{"stroke", colour}, {"stroke-width", format_fixed(width, 1)}};
    if (dash) a.push_back({"stroke-dasharray", dash});
    doc_.line({x_, y_}, {x_ + 28.0, y_}, a);
  }
  void text(const std::string& label) {
    doc_.text({x_ + 36.0, y_ + 4.0}, label, {{"fill", "#212121"}});
    y_ += kLegendRowPx;
  }
  double bottom() const { return y_; }

 private:
  SvgDocument& doc_;
  double x_;
  double y_;
};

double draw_trajectory_legend(SvgDocument& doc, double x, double y, const CleanTrajectory& c, double proximity_m,
                              double spacing_m) {
  doc.begin_group({{"id", "legend"}});
  Legend l(doc, x, y);
  if (!c.obstacles.empty()) {
    doc.circle(l.symbol_centre(), 6.0, {{"fill", kObstacleFill}, {"stroke", kObstacleStroke}});
    l.text("obstacle (truth)");
  }
  if (!c.mapped.empty()) {
    doc.circle(l.symbol_centre(), 6.0, {{"fill", "none"}, {"stroke", kMappedColour}, {"stroke-width", "1.5"}});
    l.text("obstacle as mapped");
  }
  if (!c.contours.empty()) {
    l.line_sample(kRestrictedColour, 1.5, nullptr);
    l.text("restricted area boundary");
  }
  if (!c.hits.empty()) {
    const SvgPoint s = l.symbol_centre();
    for (const double dx : {-6.0, 0.0, 6.0}) doc.circle({s.x + dx, s.y}, 1.5, {{"fill", kLaserColour}});
    if (c.hits.size() < c.finite_hits) {
      l.text("laser hits: " + count_text(c.hits.size()) + " of " + count_text(c.finite_hits) + " drawn (thinned)");
    } else {
      l.text("laser hits (" + count_text(c.hits.size()) + ")");
    }
  }
  if (!c.vehicle.empty()) {
    l.line_sample(kPathColour, 2.0, nullptr);
    l.text("vehicle path");
  }
  if (!c.vt.empty()) {
    l.line_sample(kVtColour, 1.5, kVtDash);
    l.text("virtual target path");
  }
  if (!c.waypoints.empty()) {
    const SvgPoint s = l.symbol_centre();
    doc.circle(s, 8.0, {{"fill", "none"}, {"stroke", kWaypointColour}, {"stroke-dasharray", kProximityDash}});
    doc.circle(s, 3.5, {{"fill", kWaypointColour}});
    l.text("waypoint n, proximity " + format_fixed(proximity_m, 2) + " m");
  }
  if (c.start) {
    doc.circle(l.symbol_centre(), 5.0, {{"fill", "#ffffff"}, {"stroke", kPathColour}, {"stroke-width", "2"}});
    l.text("start");
  }
  if (c.collision) {
    doc.begin_group({{"stroke", kCollisionColour}, {"stroke-width", "3"}});
    draw_cross(doc, l.symbol_centre(), 6.0);
    doc.end_group();
    l.text("collision");
  }
  l.text("grid " + format_fixed(spacing_m, decimals_for(spacing_m)) + " m, north up");
  if (c.skipped > 0) l.text(count_text(c.skipped) + " non-finite values skipped");
  doc.end_group();
  return l.bottom();
}

// ---------------------------------------------------------------- time plots

constexpr double kTimeLeftPx = 84.0;
constexpr double kTimePlotWidthPx = 620.0;
constexpr double kTimeLegendWidthPx = 280.0;
constexpr double kTimeTopPx = 48.0;
constexpr double kPanelTitlePx = 24.0;
constexpr double kPanelHeightPx = 190.0;
constexpr double kPanelGapPx = 18.0;
constexpr double kTimeBottomPx = 56.0;

double wrap360(double deg) {
  double r = std::fmod(deg, 360.0);
  if (r < 0.0) r += 360.0;
  return r >= 360.0 ? 0.0 : r;
}

struct Sample {
  double t;
  double v;
};

// A series as runs of samples to join by lines: broken at non-finite samples
// and, with wrap, where the value passes 0/360 — there the line goes to the
// edge it leaves by and resumes from the opposite edge at the same time.
std::vector<std::vector<Sample>> series_runs(const Series& s, bool wrap, std::size_t& skipped) {
  std::vector<std::vector<Sample>> runs(1);
  for (std::size_t i = 0; i < s.t_s.size(); ++i) {
    const double t = s.t_s[i];
    if (!std::isfinite(t) || !std::isfinite(s.value[i])) {
      ++skipped;
      if (!runs.back().empty()) runs.emplace_back();
      continue;
    }
    const double v = wrap ? wrap360(s.value[i]) : s.value[i];
    if (wrap && !runs.back().empty()) {
      const Sample prev = runs.back().back();
      const double jump = v - prev.v;
      if (std::abs(jump) > 180.0) {
        // Down through 0 (1 → 359 is −2°) or up through 360 (359 → 1 is +2°).
        const bool down = jump > 0.0;
        const double step = down ? jump - 360.0 : jump + 360.0;
        const double to_edge = down ? prev.v : 360.0 - prev.v;
        const double tc = prev.t + (t - prev.t) * (to_edge / std::abs(step));
        runs.back().push_back({tc, down ? 0.0 : 360.0});
        runs.emplace_back();
        runs.back().push_back({tc, down ? 360.0 : 0.0});
      }
    }
    runs.back().push_back({t, v});
  }
  if (runs.back().empty()) runs.pop_back();
  return runs;
}

struct Range {
  double lo = kInf;
  double hi = -kInf;
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(hi >= lo); }
};

// A range padded to whole ticks; a flat or empty range is opened up so the
// line does not sit on the frame.
struct Axis {
  double lo;
  double hi;
  double step;
};

Axis nice_axis(Range r, double max_intervals) {
  if (r.empty()) r = {0.0, 1.0};
  if (r.hi == r.lo) {
    const double pad = std::max(0.5, 0.05 * std::abs(r.lo));
    r = {r.lo - pad, r.hi + pad};
  }
  const double step = nice_step(r.hi - r.lo, max_intervals);
  return {std::floor(r.lo / step + 1e-9) * step, std::ceil(r.hi / step - 1e-9) * step, step};
}

void draw_panel(SvgDocument& doc, std::size_t index, const TimePlot& panel, const Axis& time, double top,
                bool time_labels) {
  const double left = kTimeLeftPx, width = kTimePlotWidthPx, height = kPanelHeightPx;
  const double bottom = top + height;
  std::vector<std::vector<std::vector<Sample>>> runs;
  std::vector<std::size_t> skipped(panel.series.size(), 0);
  Range values;
  for (std::size_t i = 0; i < panel.series.size(); ++i) {
    runs.push_back(series_runs(panel.series[i], panel.wrap_degrees, skipped[i]));
    for (const auto& run : runs.back()) {
      for (const Sample& s : run) values.add(s.v);
    }
  }
  const Axis y = panel.wrap_degrees ? Axis{0.0, 360.0, 90.0} : nice_axis(values, 6.0);
  auto sx = [&](double t) { return left + (t - time.lo) / (time.hi - time.lo) * width; };
  auto sy = [&](double v) { return top + (y.hi - v) / (y.hi - y.lo) * height; };

  const std::string id = "panel-" + count_text(index);
  doc.begin_group({{"id", id}});
  doc.text({left, top - 8.0}, panel.title, {{"font-size", "13"}, {"font-weight", "bold"}, {"fill", "#212121"}});
  doc.begin_group({{"stroke", "#e0e0e0"}, {"stroke-width", "1"}});
  for (const double t : ticks_in(time.lo, time.hi, time.step)) doc.line({sx(t), top}, {sx(t), bottom});
  for (const double v : ticks_in(y.lo, y.hi, y.step)) doc.line({left, sy(v)}, {left + width, sy(v)});
  doc.end_group();
  doc.begin_group({{"fill", "#424242"}, {"font-size", "11"}});
  const int y_decimals = decimals_for(y.step);
  for (const double v : ticks_in(y.lo, y.hi, y.step)) {
    doc.text({left - 6.0, sy(v) + 4.0}, format_fixed(v, y_decimals), {{"text-anchor", "end"}});
  }
  if (time_labels) {
    const int t_decimals = decimals_for(time.step);
    for (const double t : ticks_in(time.lo, time.hi, time.step)) {
      doc.text({sx(t), bottom + 16.0}, format_fixed(t, t_decimals), {{"text-anchor", "middle"}});
    }
  }
  doc.end_group();
  const double label_x = 22.0, label_y = top + 0.5 * height;
  doc.text({label_x, label_y}, panel.y_label,
           {{"text-anchor", "middle"},
            {"fill", "#212121"},
            {"transform", "rotate(-90 " + doc.num(label_x) + " " + doc.num(label_y) + ")"}});

  for (std::size_t i = 0; i < panel.series.size(); ++i) {
    const Series& s = panel.series[i];
    const std::string colour = kPalette[i % kPalette.size()];
    Attrs style{{"id", id + "-series-" + count_text(i)}, {"fill", "none"}, {"stroke", colour}, {"stroke-width", "1.5"}};
    if (s.dashed) style.push_back({"stroke-dasharray", kVtDash});
    doc.begin_group(style);
    for (const auto& run : runs[i]) {
      std::vector<SvgPoint> pts;
      pts.reserve(run.size());
      for (const Sample& p : run) pts.push_back({sx(p.t), sy(p.v)});
      draw_polyline_or_dot(doc, pts, colour);
    }
    doc.end_group();
  }
  doc.rect(left, top, width, height, {{"fill", "none"}, {"stroke", "#212121"}, {"stroke-width", "1"}});

  doc.begin_group({{"id", id + "-legend"}});
  Legend legend(doc, left + width + 20.0, top + 10.0);
  for (std::size_t i = 0; i < panel.series.size(); ++i) {
    const Series& s = panel.series[i];
    legend.line_sample(kPalette[i % kPalette.size()], 1.5, s.dashed ? kVtDash : nullptr);
    legend.text(skipped[i] > 0 ? s.name + " (" + count_text(skipped[i]) + " non-finite skipped)" : s.name);
  }
  doc.end_group();
  doc.end_group();
}

}  // namespace

double choose_grid_spacing_m(double extent_m) { return nice_step(extent_m, 11.0); }

void write_trajectory_svg(const TrajectoryPlot& plot, std::ostream& out) {
  const CleanTrajectory c = clean(plot);
  const MapFrame frame = fit_frame(c, plot.waypoint_proximity_m);
  const double spacing_m =
      choose_grid_spacing_m(std::max(frame.box.x_max - frame.box.x_min, frame.box.y_max - frame.box.y_min));
  const double map_right = frame.left_px + frame.width_px();
  const double map_bottom = frame.top_px + frame.height_px();
  const double legend_x = map_right + kLegendGapPx;

  // The legend's height is known only once drawn; the document's size must be
  // given first, so the legend is laid out on a scratch document.
  SvgDocument scratch(1.0, 1.0);
  const double legend_bottom =
      draw_trajectory_legend(scratch, legend_x, frame.top_px + 72.0, c, plot.waypoint_proximity_m, spacing_m);
  const double width = legend_x + kLegendWidthPx;
  const double height = std::max(map_bottom + kBottomPx, legend_bottom + 16.0);

  SvgDocument doc(width, height);
  doc.rect(0.0, 0.0, width, height, {{"fill", "#ffffff"}});
  doc.text({0.5 * width, 32.0}, plot.title,
           {{"text-anchor", "middle"}, {"font-size", "16"}, {"font-weight", "bold"}, {"fill", "#212121"}});
  draw_grid(doc, frame, spacing_m);
  draw_map(doc, frame, c, plot.waypoint_proximity_m);
  doc.rect(frame.left_px, frame.top_px, frame.width_px(), frame.height_px(),
           {{"id", "map-frame"}, {"fill", "none"}, {"stroke", "#212121"}, {"stroke-width", "1"}});
  doc.begin_group({{"id", "axis-labels"}, {"fill", "#212121"}, {"font-size", "13"}});
  doc.text({frame.left_px + 0.5 * frame.width_px(), map_bottom + 42.0}, "east Y [m]", {{"text-anchor", "middle"}});
  const double label_x = 24.0, label_y = frame.top_px + 0.5 * frame.height_px();
  doc.text({label_x, label_y}, "north X [m]",
           {{"text-anchor", "middle"}, {"transform", "rotate(-90 " + doc.num(label_x) + " " + doc.num(label_y) + ")"}});
  doc.end_group();
  draw_north_arrow(doc, legend_x + 14.0, frame.top_px);
  draw_trajectory_legend(doc, legend_x, frame.top_px + 72.0, c, plot.waypoint_proximity_m, spacing_m);
  doc.write(out);
}

void write_time_plots_svg(const std::string& title, const std::vector<TimePlot>& panels, std::ostream& out) {
  Range t_range;
  for (const TimePlot& p : panels) {
    for (const Series& s : p.series) {
      if (s.t_s.size() != s.value.size()) {
        throw std::invalid_argument("time plot \"" + p.title + "\", series \"" + s.name + "\": " +
                                    count_text(s.t_s.size()) + " times but " + count_text(s.value.size()) + " values");
      }
      for (std::size_t i = 0; i < s.t_s.size(); ++i) {
        if (std::isfinite(s.t_s[i]) && std::isfinite(s.value[i])) t_range.add(s.t_s[i]);
      }
    }
  }
  const Axis time = nice_axis(t_range, 10.0);
  const double width = kTimeLeftPx + kTimePlotWidthPx + kTimeLegendWidthPx;
  const double panel_pitch = kPanelTitlePx + kPanelHeightPx + kPanelGapPx;
  const double panels_bottom = kTimeTopPx + static_cast<double>(panels.size()) * panel_pitch - kPanelGapPx;
  const double height = std::max(panels_bottom, kTimeTopPx) + kTimeBottomPx;

  SvgDocument doc(width, height);
  doc.rect(0.0, 0.0, width, height, {{"fill", "#ffffff"}});
  doc.text({0.5 * width, 28.0}, title,
           {{"text-anchor", "middle"}, {"font-size", "16"}, {"font-weight", "bold"}, {"fill", "#212121"}});
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const double top = kTimeTopPx + static_cast<double>(i) * panel_pitch + kPanelTitlePx;
    draw_panel(doc, i, panels[i], time, top, i + 1 == panels.size());
  }
  if (!panels.empty()) {
    doc.text({kTimeLeftPx + 0.5 * kTimePlotWidthPx, panels_bottom + 42.0}, "time t [s]",
             {{"text-anchor", "middle"}, {"font-size", "13"}, {"fill", "#212121"}});
  }
  doc.write(out);
}

void write_trajectory_svg_file(const std::filesystem::path& path, const TrajectoryPlot& plot) {
  write_svg_file(path, [&](std::ostream& out) { write_trajectory_svg(plot, out); });
}

void write_time_plots_svg_file(const std::filesystem::path& path, const std::string& title,
                               const std::vector<TimePlot>& panels) {
  write_svg_file(path, [&](std::ostream& out) { write_time_plots_svg(title, panels, out); });
}

}  // namespace ugv::hostsim::report
