// SVG plots of a run: contour lines against level sets known in closed form,
// the map's orientation and scale read back from the numbers it emits,
// well-formedness, determinism, thinning, heading wrap, non-finite input and
// file errors.
//
// Frame: NF X north, Y east [m]; on the page north is up (smaller SVG y) and
// east is right (larger SVG x).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <locale>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "hostsim/report/contour.hpp"
#include "hostsim/report/plots.hpp"
#include "hostsim/report/svg.hpp"

namespace rp = ugv::hostsim::report;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// ------------------------------------------------------------ SVG reading

// "" if the text is a well-formed single-root document as far as this writer
// can produce one: every element closed in order, attribute values quoted,
// no raw '<' in values, only the five predefined entities.
std::string xml_problem(const std::string& s) {
  std::vector<std::string> open;
  int roots = 0;
  auto entity_ok = [&](std::size_t at) {
    for (const char* e : {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"}) {
      if (s.compare(at, std::char_traits<char>::length(e), e) == 0) return true;
    }
    return false;
  };
  auto name_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == ':';
  };
  std::size_t i = 0;
  while (i < s.size()) {
    if (s[i] != '<') {
      if (s[i] == '&' && !entity_ok(i)) return "bad entity at " + std::to_string(i);
      if (open.empty() && !std::isspace(static_cast<unsigned char>(s[i])))
        return "text outside the root at " + std::to_string(i);
      ++i;
      continue;
    }
    if (s.compare(i, 2, "<?") == 0) {
      const auto end = s.find("?>", i);
      if (end == std::string::npos) return "unterminated declaration";
      if (roots != 0) return "declaration after the root";
      i = end + 2;
      continue;
    }
    if (s.compare(i, 4, "<!--") == 0) {
      const auto end = s.find("-->", i);
      if (end == std::string::npos) return "unterminated comment";
      i = end + 3;
      continue;
    }
    if (s.compare(i, 2, "</") == 0) {
      const auto end = s.find('>', i);
      if (end == std::string::npos) return "unterminated end tag";
      const std::string name = s.substr(i + 2, end - i - 2);
      if (open.empty() || open.back() != name) return "</" + name + "> does not close the open element";
      open.pop_back();
      i = end + 1;
      continue;
    }
    std::size_t j = i + 1;
    while (j < s.size() && name_char(s[j])) ++j;
    const std::string name = s.substr(i + 1, j - i - 1);
    if (name.empty()) return "element without a name at " + std::to_string(i);
    if (open.empty() && ++roots > 1) return "a second root element <" + name + ">";
    std::set<std::string> attrs;
    while (true) {
      while (j < s.size() && s[j] == ' ') ++j;
      if (j >= s.size()) return "unterminated <" + name;
      if (s.compare(j, 2, "/>") == 0) {
        j += 2;
        break;
      }
      if (s[j] == '>') {
        open.push_back(name);
        ++j;
        break;
      }
      const std::size_t a = j;
      while (j < s.size() && name_char(s[j])) ++j;
      const std::string attr = s.substr(a, j - a);
      if (attr.empty()) return "junk in <" + name + "> at " + std::to_string(j);
      if (!attrs.insert(attr).second) return "attribute " + attr + " twice in <" + name + ">";
      if (s.compare(j, 2, "=\"") != 0) return "attribute " + attr + " of <" + name + "> is not quoted";
      const auto close = s.find('"', j + 2);
      if (close == std::string::npos) return "unbalanced quote in <" + name + ">";
      for (std::size_t k = j + 2; k < close; ++k) {
        if (s[k] == '<') return "raw '<' in attribute " + attr;
        if (s[k] == '&' && !entity_ok(k)) return "bad entity in attribute " + attr;
      }
      j = close + 1;
      if (j < s.size() && s[j] != ' ' && s[j] != '>' && s[j] != '/') return "no space after attribute " + attr;
    }
    i = j;
  }
  if (!open.empty()) return "<" + open.back() + "> never closed";
  if (roots != 1) return "no root element";
  return "";
}

// The text inside <g id="id" ...> ... its matching </g>, or "" if absent.
std::string group_body(const std::string& svg, const std::string& id) {
  const auto start = svg.find("<g id=\"" + id + "\"");
  if (start == std::string::npos) return "";
  const auto body = svg.find('>', start) + 1;
  int depth = 1;
  std::size_t i = body;
  while (depth > 0) {
    const auto open = svg.find("<g", i);
    const auto close = svg.find("</g>", i);
    if (close == std::string::npos) return "";
    if (open != std::string::npos && open < close && (svg[open + 2] == ' ' || svg[open + 2] == '>')) {
      ++depth;
      i = open + 2;
    } else {
      if (--depth == 0) return svg.substr(body, close - body);
      i = close + 4;
    }
  }
  return "";
}

// The opening tag <g id="id" ...> itself (where a group's style is), or "".
std::string group_tag(const std::string& svg, const std::string& id) {
  const auto start = svg.find("<g id=\"" + id + "\"");
  return start == std::string::npos ? "" : svg.substr(start, svg.find('>', start) + 1 - start);
}

using Element = std::map<std::string, std::string>;

// The attributes of every <tag .../> or <tag ...> in the text, in order.
std::vector<Element> elements(const std::string& text, const std::string& tag) {
  std::vector<Element> out;
  const std::string opener = "<" + tag + " ";
  for (auto at = text.find(opener); at != std::string::npos; at = text.find(opener, at + 1)) {
    const auto end = text.find('>', at);
    Element e;
    std::size_t i = at + opener.size();
    while (i < end) {
      const auto eq = text.find("=\"", i);
      if (eq == std::string::npos || eq > end) break;
      const auto close = text.find('"', eq + 2);
      std::string name = text.substr(i, eq - i);
      name.erase(0, name.find_first_not_of(' '));
      e[name] = text.substr(eq + 2, close - eq - 2);
      i = close + 1;
    }
    out.push_back(e);
  }
  return out;
}

double num(const Element& e, const std::string& name) {
  const auto it = e.find(name);
  EXPECT_NE(it, e.end()) << "no attribute " << name;
  return it == e.end() ? kNaN : std::stod(it->second);
}

std::vector<rp::SvgPoint> points_of(const Element& polyline) {
  std::istringstream in(polyline.at("points"));
  std::vector<rp::SvgPoint> out;
  double x, y;
  while (in >> x >> y) out.push_back({x, y});
  return out;
}

std::string trajectory_svg(const rp::TrajectoryPlot& plot) {
  std::ostringstream out;
  rp::write_trajectory_svg(plot, out);
  return out.str();
}

std::string time_svg(const std::string& title, const std::vector<rp::TimePlot>& panels) {
  std::ostringstream out;
  rp::write_time_plots_svg(title, panels, out);
  return out.str();
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A scene with every kind of content, for the format-level checks.
rp::TrajectoryPlot full_scene() {
  rp::TrajectoryPlot p;
  p.title = "run <1> & \"obstacles\" 'A'";
  p.obstacles = {{4.0, 1.0, 0.5, "O1"}, {7.0, -1.0, 0.3, "O<2>"}};
  p.mapped_obstacles = {{4.05, 1.02, 0.48, ""}};
  p.restricted_contours = {{{3.0, 0.0}, {3.5, 1.0}, {4.0, 2.0}, {3.0, 0.0}}};
  for (int i = 0; i < 200; ++i)
    p.laser_hits.push_back({4.0 + 0.5 * std::cos(i * 0.03), 1.0 + 0.5 * std::sin(i * 0.03)});
  for (int i = 0; i <= 100; ++i) p.vehicle_path.push_back({0.1 * i, 0.5 * std::sin(0.1 * i)});
  for (int i = 0; i <= 100; ++i) p.vt_path.push_back({0.1 * i + 0.4, 0.5 * std::sin(0.1 * i + 0.4)});
  p.waypoints = {{5.0, 0.0}, {10.0, 0.0}};
  p.collision = rp::Point{6.9, -0.7};
  return p;
}

std::vector<rp::TimePlot> heading_and_speed() {
  rp::Series cmd{"commanded", {}, {}, true};
  rp::Series act{"actual", {}, {}, false};
  rp::Series v{"speed", {}, {}, false};
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.1 * i;
    cmd.t_s.push_back(t);
    cmd.value.push_back(300.0 + 6.0 * t);
    act.t_s.push_back(t);
    act.value.push_back(300.0 + 6.0 * t - 5.0 * std::exp(-t));
    v.t_s.push_back(t);
    v.value.push_back(0.5 * (1.0 - std::exp(-t)));
  }
  return {{"heading", "heading θ [deg]", {cmd, act}, true}, {"speed", "speed [m/s]", {v}, false}};
}

double gaussian(double x, double y, double cx, double cy, double sigma) {
  return std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2.0 * sigma * sigma));
}

double shoelace_area(const std::vector<rp::Point>& loop) {
  double a = 0.0;
  for (std::size_t i = 0; i + 1 < loop.size(); ++i) {
    a += loop[i].x_m * loop[i + 1].y_m - loop[i + 1].x_m * loop[i].y_m;
  }
  return 0.5 * std::abs(a);
}

}  // namespace

// ------------------------------------------------------------------ contours

TEST(ContourLines, GaussianLevelSetIsOneClosedCircleOfTheExactRadius) {
  // exp(-r²/2σ²) = L  ⇔  r = σ·sqrt(-2 ln L). Linear interpolation along a
  // cell edge errs by O(h²·f''/f') ≈ 0.2·h² here (f'/f = -r/σ², f''/f =
  // r²/σ⁴ − 1/σ²), so h/10 holds with a wide margin for h ≤ 0.1 while a
  // wrong interpolation (e.g. edge midpoints, error up to h/2) fails it.
  const double sigma = 1.0, radius = 2.0;
  const double level = std::exp(-radius * radius / (2.0 * sigma * sigma));
  const auto f = [&](double x, double y) { return gaussian(x, y, 0.0, 0.0, sigma); };
  // A box not centred on the blob, so no grid symmetry hides an error.
  for (const double cell : {0.1, 0.05, 0.0137}) {
    SCOPED_TRACE(cell);
    const auto lines = rp::contour_lines(f, level, {-3.1, 2.93, -2.71, 3.3}, cell);
    ASSERT_EQ(lines.size(), 1u);
    const auto& loop = lines[0];
    EXPECT_TRUE(rp::is_closed(loop));
    double worst = 0.0;
    std::set<int> octants;
    for (const auto& p : loop) {
      worst = std::max(worst, std::abs(std::hypot(p.x_m, p.y_m) - radius));
      octants.insert(
          static_cast<int>(std::floor((std::atan2(p.y_m, p.x_m) + std::numbers::pi) / (std::numbers::pi / 4))) % 8);
    }
    EXPECT_LE(worst, cell / 10.0);
    EXPECT_EQ(octants.size(), 8u);
    // About one point per cell crossed: the perimeter over the cell size, times 1..√2.
    EXPECT_GE(loop.size(), static_cast<std::size_t>(2.0 * std::numbers::pi * radius / cell));
    // Chords cut inside the circle: the area is slightly less than πr².
    EXPECT_NEAR(shoelace_area(loop), std::numbers::pi * radius * radius, 0.01 * std::numbers::pi * radius * radius);
  }
}

TEST(ContourLines, OverlappingBlobsMergeDistantBlobsStaySeparate) {
  const double level = 0.3;
  const auto near = [](double x, double y) { return gaussian(x, y, 0.0, -1.0, 1.0) + gaussian(x, y, 0.0, 1.0, 1.0); };
  const auto merged = rp::contour_lines(near, level, {-4, 4, -5, 5}, 0.05);
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_TRUE(rp::is_closed(merged[0]));
  // One loop around both centres: it reaches beyond each of them to the east and west.
  double y_min = kInf, y_max = -kInf;
  for (const auto& p : merged[0]) {
    y_min = std::min(y_min, p.y_m);
    y_max = std::max(y_max, p.y_m);
  }
  EXPECT_LT(y_min, -2.0);
  EXPECT_GT(y_max, 2.0);

  const auto far = [](double x, double y) { return gaussian(x, y, 0.0, -5.0, 1.0) + gaussian(x, y, 0.0, 5.0, 1.0); };
  const auto apart = rp::contour_lines(far, level, {-4, 4, -9, 9}, 0.05);
  ASSERT_EQ(apart.size(), 2u);
  const double r = std::sqrt(-2.0 * std::log(level));  // the other blob adds < 1e-5 here
  std::set<int> sides;
  for (const auto& loop : apart) {
    EXPECT_TRUE(rp::is_closed(loop));
    const double cy = loop[0].y_m > 0 ? 5.0 : -5.0;
    sides.insert(cy > 0 ? 1 : -1);
    for (const auto& p : loop) EXPECT_NEAR(std::hypot(p.x_m, p.y_m - cy), r, 0.005);
  }
  EXPECT_EQ(sides.size(), 2u);
}

TEST(ContourLines, NoLineWhenTheLevelIsOutsideTheFieldsRange) {
  const auto f = [](double x, double y) { return gaussian(x, y, 0.0, 0.0, 1.0); };
  EXPECT_TRUE(rp::contour_lines(f, 1.5, {-3, 3, -3, 3}, 0.1).empty());   // above the maximum
  EXPECT_TRUE(rp::contour_lines(f, -0.1, {-3, 3, -3, 3}, 0.1).empty());  // everywhere inside
}

TEST(ContourLines, LineLeavingTheBoxIsOpenAndEndsOnItsEdge) {
  // f = X: the level set X = 0.3 is a straight east-west line across the box.
  const auto lines = rp::contour_lines([](double x, double) { return x; }, 0.3, {-1, 1, -2, 2}, 0.1);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_FALSE(rp::is_closed(lines[0]));
  for (const auto& p : lines[0]) EXPECT_NEAR(p.x_m, 0.3, 1e-12);
  const double a = lines[0].front().y_m, b = lines[0].back().y_m;
  EXPECT_DOUBLE_EQ(std::min(a, b), -2.0);
  EXPECT_DOUBLE_EQ(std::max(a, b), 2.0);
}

TEST(ContourLines, SaddleCellIsResolvedByItsCentreValue) {
  // f = X·Y on a 3×3 grid whose middle cell straddles the origin: its corners
  // alternate ±0.0625 and its centre is 0. At level +0.01 the centre is
  // outside, so the branches in the quadrants X·Y > 0 stay apart; at −0.01 it
  // is inside, and the branches in X·Y < 0 stay apart. Joined the other way, a
  // line would pass from one quadrant to the opposite one.
  const auto f = [](double x, double y) { return x * y; };
  const rp::Box box{-0.75, 0.75, -0.75, 0.75};
  for (const double level : {0.01, -0.01}) {
    SCOPED_TRACE(level);
    const auto lines = rp::contour_lines(f, level, box, 0.5);
    ASSERT_EQ(lines.size(), 2u);
    std::set<bool> north_sides;
    for (const auto& line : lines) {
      EXPECT_FALSE(rp::is_closed(line));
      std::set<bool> north;
      for (const auto& p : line) {
        EXPECT_GT(p.x_m * p.y_m * level, 0.0) << "point in the wrong quadrants";
        north.insert(p.x_m > 0.0);
      }
      EXPECT_EQ(north.size(), 1u) << "a line crosses the saddle cell";
      north_sides.insert(*north.begin());
    }
    EXPECT_EQ(north_sides.size(), 2u);
  }
}

TEST(ContourLines, RefusesAnOversizedGridBeforeSamplingAndBadArguments) {
  int calls = 0;
  const auto counting = [&](double, double) {
    ++calls;
    return 0.0;
  };
  try {
    (void)rp::contour_lines(counting, 0.5, {0, 2000, 0, 2000}, 1.0);  // 4·10⁶ cells
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the limit of 1000000 cells"), std::string::npos) << e.what();
  }
  EXPECT_EQ(calls, 0);
  EXPECT_NO_THROW((void)rp::contour_lines(counting, 0.5, {0, 1000, 0, 1000}, 1.0));  // exactly at the cap
  EXPECT_THROW((void)rp::contour_lines(counting, 0.5, {0, 1, 0, 1}, 0.0), std::invalid_argument);
  EXPECT_THROW((void)rp::contour_lines(counting, 0.5, {0, 1, 0, 1}, kNaN), std::invalid_argument);
  EXPECT_THROW((void)rp::contour_lines(counting, 0.5, {1, 0, 0, 1}, 0.1), std::invalid_argument);
  EXPECT_THROW((void)rp::contour_lines(counting, 0.5, {0, kInf, 0, 1}, 0.1), std::invalid_argument);
  EXPECT_THROW((void)rp::contour_lines(counting, kNaN, {0, 1, 0, 1}, 0.1), std::invalid_argument);
}

TEST(ContourLines, NonFiniteFieldIsAnErrorNamingWhere) {
  const auto f = [](double x, double y) { return (x > 0.45 && y > 0.45) ? kNaN : 0.0; };
  try {
    (void)rp::contour_lines(f, 0.5, {0, 1, 0, 1}, 0.1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not finite at (x 0.5 m, y 0.5 m)"), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------ SVG writer

namespace {
// Every number-related facet of a stream set to a German-style locale: decimal
// comma, '.' as thousands separator grouped by three.
struct CommaDecimal : std::numpunct<char> {
  char do_decimal_point() const override { return ','; }
  char do_thousands_sep() const override { return '.'; }
  std::string do_grouping() const override { return "\3"; }
};
}  // namespace

TEST(SvgWriter, NumbersHaveFixedDecimalsWhateverTheLocale) {
  EXPECT_EQ(rp::format_fixed(1234.5, 2), "1234.50");
  EXPECT_EQ(rp::format_fixed(-0.125, 2), "-0.12");  // round-half-even of the exact binary value
  EXPECT_EQ(rp::format_fixed(-0.001, 2), "0.00");   // no "-0.00"
  EXPECT_EQ(rp::format_fixed(2.0, 0), "2");
  EXPECT_EQ(rp::format_fixed(1e6, 1), "1000000.0");

  const std::string classic = trajectory_svg(full_scene());
  const std::string classic_time = time_svg("t", heading_and_speed());
  const std::locale previous = std::locale::global(std::locale(std::locale::classic(), new CommaDecimal));
  std::ostringstream imbued;
  imbued.imbue(std::locale(std::locale::classic(), new CommaDecimal));
  rp::write_trajectory_svg(full_scene(), imbued);
  const std::string commas = trajectory_svg(full_scene());
  const std::string commas_time = time_svg("t", heading_and_speed());
  const std::string formatted = rp::format_fixed(1234.5, 2);
  std::locale::global(previous);
  EXPECT_EQ(formatted, "1234.50");
  EXPECT_EQ(imbued.str(), classic);
  EXPECT_EQ(commas, classic);
  EXPECT_EQ(commas_time, classic_time);
}

TEST(SvgWriter, RefusesNonFiniteNumbers) {
  EXPECT_THROW((void)rp::format_fixed(kNaN, 2), std::invalid_argument);
  EXPECT_THROW((void)rp::format_fixed(kInf, 2), std::invalid_argument);
  EXPECT_THROW((void)rp::format_fixed(-kInf, 2), std::invalid_argument);
  rp::SvgDocument doc(10, 10);
  EXPECT_THROW(doc.circle({kNaN, 1}, 1), std::invalid_argument);
  EXPECT_THROW(doc.polyline({{0, 0}, {1, kInf}}), std::invalid_argument);
  EXPECT_THROW(doc.polyline({{0, 0}}), std::invalid_argument);
}

TEST(SvgWriter, EscapesTextAndKeepsTheDocumentBalanced) {
  EXPECT_EQ(rp::xml_escape(R"(a<b>&"c"'d')"), "a&lt;b&gt;&amp;&quot;c&quot;&apos;d&apos;");
  rp::SvgDocument doc(100, 50, 1);
  doc.begin_group({{"id", "x\"y"}, {"class", "<&>"}});
  doc.text({1, 2}, "</text><script>");
  doc.circle({3, 4}, 5);
  EXPECT_THROW((void)doc.str(), std::logic_error);  // a group still open
  doc.end_group();
  EXPECT_THROW(doc.end_group(), std::logic_error);
  const std::string s = doc.str();
  EXPECT_EQ(xml_problem(s), "") << s;
  EXPECT_NE(s.find("viewBox=\"0 0 100.0 50.0\""), std::string::npos) << s;
  EXPECT_NE(s.find("<circle cx=\"3.0\" cy=\"4.0\" r=\"5.0\"/>"), std::string::npos) << s;
  EXPECT_NE(s.find("&lt;/text&gt;&lt;script&gt;"), std::string::npos) << s;
  // The checker itself catches what it is meant to.
  EXPECT_NE(xml_problem("<svg><g></svg>"), "");
  EXPECT_NE(xml_problem("<svg a=\"1></svg>"), "");
  EXPECT_NE(xml_problem("<svg a=1/>"), "");
  EXPECT_NE(xml_problem("<svg/><svg/>"), "");
  EXPECT_NE(xml_problem("<svg>a & b</svg>"), "");
}

// ------------------------------------------------------------------ trajectory

TEST(ReportTrajectory, NorthIsUpEastIsRightAtOneScale) {
  rp::TrajectoryPlot p;
  p.title = "orientation";
  p.obstacles = {{0.0, 0.0, 1.0, "origin"}, {10.0, 0.0, 1.0, "north"}, {0.0, 10.0, 0.5, "east"}};
  p.vehicle_path = {{0.0, 0.0}, {5.0, 5.0}};
  const std::string svg = trajectory_svg(p);
  ASSERT_EQ(xml_problem(svg), "");
  const auto c = elements(group_body(svg, "obstacles"), "circle");
  ASSERT_EQ(c.size(), 3u);
  const double ox = num(c[0], "cx"), oy = num(c[0], "cy");
  // North: smaller SVG y, same x. East: larger SVG x, same y.
  EXPECT_LT(num(c[1], "cy"), oy);
  EXPECT_NEAR(num(c[1], "cx"), ox, 0.011);
  EXPECT_GT(num(c[2], "cx"), ox);
  EXPECT_NEAR(num(c[2], "cy"), oy, 0.011);
  // 10 m north and 10 m east are the same length on the page, and radii use that scale.
  const double px_per_m_north = (oy - num(c[1], "cy")) / 10.0;
  const double px_per_m_east = (num(c[2], "cx") - ox) / 10.0;
  EXPECT_GT(px_per_m_north, 10.0);
  EXPECT_NEAR(px_per_m_north, px_per_m_east, 0.002);
  EXPECT_NEAR(num(c[0], "r"), 1.0 * px_per_m_north, 0.011);
  EXPECT_NEAR(num(c[2], "r"), 0.5 * px_per_m_north, 0.011);
  // The path's (5 N, 5 E) point: up and right by the same amount.
  const auto path = elements(group_body(svg, "vehicle-path"), "polyline");
  ASSERT_EQ(path.size(), 1u);
  const auto pts = points_of(path[0]);
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_NEAR(pts[0].x, ox, 0.011);
  EXPECT_NEAR(pts[0].y, oy, 0.011);
  EXPECT_NEAR(pts[1].x, ox + 5.0 * px_per_m_east, 0.03);
  EXPECT_NEAR(pts[1].y, oy - 5.0 * px_per_m_north, 0.03);
  // Grid lines: the same pitch across and down.
  std::vector<double> xs, ys;
  for (const auto& l : elements(group_body(svg, "grid"), "line")) {
    if (l.at("x1") == l.at("x2")) xs.push_back(num(l, "x1"));
    if (l.at("y1") == l.at("y2")) ys.push_back(num(l, "y1"));
  }
  ASSERT_GE(xs.size(), 3u);
  ASSERT_GE(ys.size(), 5u);
  std::sort(xs.begin(), xs.end());
  std::sort(ys.begin(), ys.end());
  const double pitch = xs[1] - xs[0];
  for (std::size_t i = 1; i < xs.size(); ++i) EXPECT_NEAR(xs[i] - xs[i - 1], pitch, 0.011);
  for (std::size_t i = 1; i < ys.size(); ++i) EXPECT_NEAR(ys[i] - ys[i - 1], pitch, 0.011);
  EXPECT_NEAR(pitch / px_per_m_north, 2.0, 0.01);  // about 13 m of map: a 2 m grid
  EXPECT_NE(svg.find(">east Y [m]</text>"), std::string::npos);
  EXPECT_NE(svg.find(">north X [m]</text>"), std::string::npos);
  EXPECT_NE(svg.find("id=\"north-arrow\""), std::string::npos);
  EXPECT_NE(svg.find(">orientation</text>"), std::string::npos);
}

TEST(ReportTrajectory, EverythingDrawnLiesInsideTheMapFrame) {
  const auto p = full_scene();
  const std::string svg = trajectory_svg(p);
  const auto frames = elements(svg, "rect");
  const auto frame = std::find_if(frames.begin(), frames.end(),
                                  [](const Element& e) { return e.count("id") && e.at("id") == "map-frame"; });
  ASSERT_NE(frame, frames.end());
  const double left = num(*frame, "x"), top = num(*frame, "y");
  const double right = left + num(*frame, "width"), bottom = top + num(*frame, "height");
  for (const char* id : {"obstacles", "laser-hits", "mapped-obstacles", "waypoint-proximity", "start"}) {
    SCOPED_TRACE(id);
    const auto circles = elements(group_body(svg, id), "circle");
    ASSERT_FALSE(circles.empty());
    for (const auto& c : circles) {
      EXPECT_GE(num(c, "cx") - num(c, "r"), left);
      EXPECT_LE(num(c, "cx") + num(c, "r"), right);
      EXPECT_GE(num(c, "cy") - num(c, "r"), top);
      EXPECT_LE(num(c, "cy") + num(c, "r"), bottom);
    }
  }
  for (const char* id : {"vehicle-path", "vt-path", "restricted-areas"}) {
    SCOPED_TRACE(id);
    for (const auto& l : elements(group_body(svg, id), "polyline")) {
      for (const auto& pt : points_of(l)) {
        EXPECT_TRUE(pt.x >= left && pt.x <= right && pt.y >= top && pt.y <= bottom);
      }
    }
  }
}

TEST(ReportTrajectory, OutputIsWellFormedAndDeterministic) {
  const std::string a = trajectory_svg(full_scene());
  EXPECT_EQ(xml_problem(a), "");
  EXPECT_EQ(trajectory_svg(full_scene()), a);
  EXPECT_NE(a.find(">run &lt;1&gt; &amp; &quot;obstacles&quot; &apos;A&apos;</text>"), std::string::npos);
  EXPECT_NE(a.find(">O&lt;2&gt;</text>"), std::string::npos);
  // Waypoints numbered from 1, the collision drawn.
  EXPECT_NE(group_body(a, "waypoint-numbers").find(">2</text>"), std::string::npos);
  EXPECT_EQ(elements(group_body(a, "collision"), "line").size(), 2u);
  // An empty plot is still a valid document.
  const std::string empty = trajectory_svg({});
  EXPECT_EQ(xml_problem(empty), "");
  EXPECT_EQ(elements(group_body(empty, "start"), "circle").size(), 1u);
}

TEST(ReportTrajectory, GridSpacingGivesFiveToTwelveLines) {
  const std::set<double> series{0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500};
  for (const double extent : {1.5, 2.0, 3.7, 5.5, 5.6, 8.0, 11.0, 11.1, 20.0, 27.6, 33.0, 55.1, 100.0, 150.0, 999.0}) {
    SCOPED_TRACE(extent);
    const double s = rp::choose_grid_spacing_m(extent);
    bool in_series = false;
    for (const double v : series) in_series = in_series || std::abs(s - v) < 1e-9 * v;
    EXPECT_TRUE(in_series) << s;
    const double lines = std::floor(extent / s + 1e-9) + 1.0;
    EXPECT_GE(lines, 5.0);
    EXPECT_LE(lines, 12.0);
  }
  EXPECT_DOUBLE_EQ(rp::choose_grid_spacing_m(8.0), 1.0);
  EXPECT_DOUBLE_EQ(rp::choose_grid_spacing_m(30.0), 5.0);
}

TEST(ReportTrajectory, LaserHitsAreThinnedToTheStatedMaximumAndTheLegendSaysSo) {
  rp::TrajectoryPlot p;
  const std::size_t n = 50000;
  for (std::size_t i = 0; i < n; ++i) p.laser_hits.push_back({static_cast<double>(i) * 0.001, 1.0});
  const std::string svg = trajectory_svg(p);
  const auto dots = elements(group_body(svg, "laser-hits"), "circle");
  EXPECT_EQ(dots.size(), rp::kMaxDrawnLaserHits);
  EXPECT_NE(svg.find("laser hits: 20000 of 50000 drawn (thinned)"), std::string::npos);
  // Spread over the whole run, not its first part: the dots reach both ends
  // of a path laid along them (the path fixes the frame whatever is drawn).
  p.vehicle_path = {p.laser_hits.front(), p.laser_hits.back()};
  const std::string anchored = trajectory_svg(p);
  const auto ends = points_of(elements(group_body(anchored, "vehicle-path"), "polyline").at(0));
  double y_min = kInf, y_max = -kInf;
  for (const auto& d : elements(group_body(anchored, "laser-hits"), "circle")) {
    y_min = std::min(y_min, num(d, "cy"));
    y_max = std::max(y_max, num(d, "cy"));
  }
  EXPECT_GT(y_max - y_min, 0.999 * std::abs(ends[0].y - ends[1].y));
  p.vehicle_path.clear();
  EXPECT_EQ(trajectory_svg(p), svg);

  rp::TrajectoryPlot few;
  for (int i = 0; i < 500; ++i) few.laser_hits.push_back({0.01 * i, 0.0});
  const std::string few_svg = trajectory_svg(few);
  EXPECT_EQ(elements(group_body(few_svg, "laser-hits"), "circle").size(), 500u);
  EXPECT_NE(few_svg.find("laser hits (500)"), std::string::npos);
}

TEST(ReportTrajectory, NonFiniteInputIsSkippedCountedAndNeverPrinted) {
  rp::TrajectoryPlot p = full_scene();
  p.vehicle_path = {{0, 0}, {1, 1}, {kNaN, 2}, {3, 3}, {4, 4}};
  p.laser_hits.push_back({kInf, 0.0});
  p.obstacles.push_back({1.0, 1.0, kNaN, "bad"});
  p.waypoints.insert(p.waypoints.begin(), {kNaN, kNaN});
  const std::string svg = trajectory_svg(p);
  EXPECT_EQ(xml_problem(svg), "");
  const std::string text = lower(svg);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
  EXPECT_NE(svg.find("4 non-finite values skipped"), std::string::npos);
  EXPECT_EQ(elements(group_body(svg, "vehicle-path"), "polyline").size(), 2u);  // broken at the NaN
  EXPECT_EQ(elements(group_body(svg, "obstacles"), "circle").size(), 2u);
  // The skipped waypoint keeps its number: the others are 2 and 3.
  const std::string numbers = group_body(svg, "waypoint-numbers");
  EXPECT_EQ(numbers.find(">1</text>"), std::string::npos);
  EXPECT_NE(numbers.find(">3</text>"), std::string::npos);
  EXPECT_EQ(trajectory_svg(full_scene()).find("non-finite"), std::string::npos);

  rp::TrajectoryPlot negative;
  negative.obstacles = {{0, 0, -1, ""}};
  EXPECT_THROW((void)trajectory_svg(negative), std::invalid_argument);
}

// ------------------------------------------------------------------ time plots

TEST(ReportTimePlots, WrapDegreesBreaksTheLineAt359To1) {
  rp::Series heading{"heading", {0, 1, 2, 3, 4, 5, 6}, {353, 355, 357, 359, 1, 3, 5}, false};
  rp::TimePlot wrapped{"heading", "θ [deg]", {heading}, true};
  const std::string svg = time_svg("wrap", {wrapped});
  ASSERT_EQ(xml_problem(svg), "");
  const auto lines = elements(group_body(svg, "panel-0-series-0"), "polyline");
  ASSERT_EQ(lines.size(), 2u);
  const auto first = points_of(lines[0]), second = points_of(lines[1]);
  const auto rects = elements(group_body(svg, "panel-0"), "rect");
  ASSERT_EQ(rects.size(), 1u);
  const double top = num(rects[0], "y"), bottom = top + num(rects[0], "height");
  // The first part runs up to the 360° edge, the second from the 0° edge, at
  // the moment of the crossing (t = 3.5 s, halfway from 359° to 1°).
  EXPECT_NEAR(first.back().y, top, 0.011);
  EXPECT_NEAR(second.front().y, bottom, 0.011);
  EXPECT_NEAR(first.back().x, second.front().x, 0.011);
  EXPECT_NEAR(first.back().x, 0.5 * (first[first.size() - 2].x + second[1].x), 0.011);
  for (const auto* run : {&first, &second}) {
    for (std::size_t i = 1; i < run->size(); ++i)
      EXPECT_LT(std::abs((*run)[i].y - (*run)[i - 1].y), 0.1 * (bottom - top));
  }
  // Without wrap the same values are one line (with its jump drawn).
  rp::TimePlot plain = wrapped;
  plain.wrap_degrees = false;
  EXPECT_EQ(elements(group_body(time_svg("plain", {plain}), "panel-0-series-0"), "polyline").size(), 1u);
  // Values outside [0, 360) are wrapped onto the axis: 370 is drawn as 10, −10 as 350.
  rp::Series outside{"outside", {0, 1}, {370, -10}, false};
  const auto out_svg = time_svg("o", {{"h", "θ [deg]", {outside}, true}});
  const auto out_lines = elements(group_body(out_svg, "panel-0-series-0"), "polyline");
  ASSERT_EQ(out_lines.size(), 2u);  // 10 → 350 passes 0
  const auto p0 = points_of(out_lines[0]).front();
  EXPECT_NEAR(p0.y, bottom - (bottom - top) * 10.0 / 360.0, 0.011);
}

TEST(ReportTimePlots, PanelsShareTheTimeAxisWithTheirOwnValueRanges) {
  rp::Series a{"a", {0, 5, 10}, {1, 2, 3}, false};
  rp::Series b{"b", {5, 20}, {-100, 100}, true};
  const std::string svg = time_svg("shared", {{"A", "a", {a}, false}, {"B", "b", {b}, false}});
  ASSERT_EQ(xml_problem(svg), "");
  const auto pa = points_of(elements(group_body(svg, "panel-0-series-0"), "polyline").at(0));
  const auto pb = points_of(elements(group_body(svg, "panel-1-series-0"), "polyline").at(0));
  ASSERT_EQ(pa.size(), 3u);
  ASSERT_EQ(pb.size(), 2u);
  EXPECT_NEAR(pa[1].x, pb[0].x, 0.011);  // t = 5 s in both panels
  EXPECT_GT(pb[1].x, pa[2].x);           // 20 s lies right of 10 s
  EXPECT_EQ(group_tag(svg, "panel-0-series-0").find("stroke-dasharray"), std::string::npos);
  EXPECT_NE(group_tag(svg, "panel-1-series-0").find("stroke-dasharray"), std::string::npos);
  EXPECT_NE(group_body(svg, "panel-0-legend").find(">a</text>"), std::string::npos);
  EXPECT_NE(group_body(svg, "panel-1-legend").find(">b</text>"), std::string::npos);
  EXPECT_NE(svg.find(">time t [s]</text>"), std::string::npos);
  // Each panel spans its own data: the extremes of both series reach close to their frames.
  for (const char* id : {"panel-0", "panel-1"}) {
    SCOPED_TRACE(id);
    const auto r = elements(group_body(svg, id), "rect").at(0);
    const auto pts = points_of(elements(group_body(svg, std::string(id) + "-series-0"), "polyline").at(0));
    double y_min = kInf, y_max = -kInf;
    for (const auto& p : pts) {
      y_min = std::min(y_min, p.y);
      y_max = std::max(y_max, p.y);
    }
    EXPECT_GT(y_max - y_min, 0.5 * num(r, "height"));
  }
}

TEST(ReportTimePlots, WellFormedDeterministicAndNonFiniteSkipped) {
  auto panels = heading_and_speed();
  const std::string a = time_svg("heading <cmd> & actual", panels);
  EXPECT_EQ(xml_problem(a), "");
  EXPECT_EQ(time_svg("heading <cmd> & actual", panels), a);
  panels[1].series[0].value[50] = kNaN;
  panels[1].series[0].t_s[60] = kInf;
  const std::string b = time_svg("t", panels);
  EXPECT_EQ(xml_problem(b), "");
  EXPECT_EQ(lower(b).find("nan"), std::string::npos);
  EXPECT_EQ(lower(b).find("inf"), std::string::npos);
  EXPECT_NE(group_body(b, "panel-1-legend").find("speed (2 non-finite skipped)"), std::string::npos);
  EXPECT_EQ(elements(group_body(b, "panel-1-series-0"), "polyline").size(), 3u);
  EXPECT_EQ(xml_problem(time_svg("none", {})), "");

  rp::Series bad{"bad", {0, 1, 2}, {0, 1}, false};
  try {
    (void)time_svg("x", {{"P", "y", {bad}, false}});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("\"bad\": 3 times but 2 values"), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------ files

TEST(ReportFile, WritesTheDocumentAndNamesAnUnwritablePath) {
  const auto dir = std::filesystem::temp_directory_path() / ("ugv-report-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "trajectory.svg";
  rp::write_trajectory_svg_file(file, full_scene());
  std::ifstream in(file, std::ios::binary);
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(written, trajectory_svg(full_scene()));

  for (const auto& bad : {dir / "no-such-dir" / "plot.svg", dir}) {
    SCOPED_TRACE(bad.string());
    try {
      rp::write_time_plots_svg_file(bad, "t", heading_and_speed());
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    }
  }
  // A writer that fails leaves no file behind.
  const auto partial = dir / "partial.svg";
  EXPECT_THROW(rp::write_svg_file(partial,
                                  [](std::ostream& out) {
                                    out << "<svg>";
                                    throw std::runtime_error("failed midway");
                                  }),
               std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(partial));
  std::filesystem::remove_all(dir);
}
