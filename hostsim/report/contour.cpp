// Marching squares and the joining of its pieces (conventions in contour.hpp).
//
// Every crossing lies on a grid edge, and each grid edge belongs to at most two
// cells, each of which uses a crossing edge in exactly one segment. So joined
// by edge (not by coordinates, which would need a tolerance) every crossing has
// at most two neighbours, and the pieces form simple chains and loops.
#include "hostsim/report/contour.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace ugv::hostsim::report {

namespace {

std::string position_text(double x, double y) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(x %.6g m, y %.6g m)", x, y);
  return buf;
}

struct Crossing {
  Point p;
  std::array<int64_t, 2> neighbour{-1, -1};
  int degree = 0;
  bool visited = false;
};

class Grid {
 public:
  Grid(const std::function<double(double, double)>& f, double level, Box box, double cell_m)
      : f_(f), level_(level), box_(box) {
    if (!std::isfinite(box.x_min) || !std::isfinite(box.x_max) || !std::isfinite(box.y_min) ||
        !std::isfinite(box.y_max) || !(box.x_max > box.x_min) || !(box.y_max > box.y_min)) {
      throw std::invalid_argument("contour_lines: the box must be finite with x_max > x_min and y_max > y_min");
    }
    if (!std::isfinite(cell_m) || !(cell_m > 0.0)) {
      throw std::invalid_argument("contour_lines: cell_m must be finite and > 0");
    }
    if (!std::isfinite(level)) throw std::invalid_argument("contour_lines: the level must be finite");
    const double nx = std::max(1.0, std::ceil((box.x_max - box.x_min) / cell_m));
    const double ny = std::max(1.0, std::ceil((box.y_max - box.y_min) / cell_m));
    if (nx * ny > static_cast<double>(kMaxContourCells)) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "contour_lines: a grid of %.0f x %.0f cells (cell %.6g m) exceeds the limit of %.0f cells; "
                    "use a larger cell or a smaller box",
                    nx, ny, cell_m, static_cast<double>(kMaxContourCells));
      throw std::invalid_argument(buf);
    }
    nx_ = static_cast<int64_t>(nx);
    ny_ = static_cast<int64_t>(ny);
    dx_ = (box.x_max - box.x_min) / nx;
    dy_ = (box.y_max - box.y_min) / ny;
    values_.resize(static_cast<size_t>((nx_ + 1) * (ny_ + 1)));
    for (int64_t j = 0; j <= ny_; ++j) {
      for (int64_t i = 0; i <= nx_; ++i) values_[static_cast<size_t>(j * (nx_ + 1) + i)] = sample(x_at(i), y_at(j));
    }
  }

  std::vector<std::vector<Point>> lines() {
    for (int64_t j = 0; j < ny_; ++j) {
      for (int64_t i = 0; i < nx_; ++i) march(i, j);
    }
    std::vector<int64_t> ids;
    ids.reserve(crossings_.size());
    for (const auto& [id, c] : crossings_) ids.push_back(id);
    std::sort(ids.begin(), ids.end());
    std::vector<std::vector<Point>> out;
    // Open chains first, from either of their ends (the lower edge id), so no
    // chain is started in its middle.
    for (const int64_t id : ids) {
      if (crossings_.at(id).degree == 1 && !crossings_.at(id).visited) add(out, walk(id), false);
    }
    for (const int64_t id : ids) {
      if (!crossings_.at(id).visited) add(out, walk(id), true);
    }
    return out;
  }

 private:
  double x_at(int64_t i) const { return i == nx_ ? box_.x_max : box_.x_min + static_cast<double>(i) * dx_; }
  double y_at(int64_t j) const { return j == ny_ ? box_.y_max : box_.y_min + static_cast<double>(j) * dy_; }
  double value(int64_t i, int64_t j) const { return values_[static_cast<size_t>(j * (nx_ + 1) + i)]; }

  double sample(double x, double y) const {
    const double v = f_(x, y);
    if (!std::isfinite(v)) {
      throw std::invalid_argument("contour_lines: f is not finite at " + position_text(x, y));
    }
    return v;
  }

  // Edges along X: (i,j)-(i+1,j); along Y: (i,j)-(i,j+1), numbered after them.
  int64_t x_edge(int64_t i, int64_t j) const { return j * nx_ + i; }
  int64_t y_edge(int64_t i, int64_t j) const { return nx_ * (ny_ + 1) + i * ny_ + j; }

  Point crossing_point(int64_t edge) const {
    int64_t i0, j0, i1, j1;
    const int64_t x_edges = nx_ * (ny_ + 1);
    if (edge < x_edges) {
      j0 = edge / nx_;
      i0 = edge % nx_;
      i1 = i0 + 1;
      j1 = j0;
    } else {
      i0 = (edge - x_edges) / ny_;
      j0 = (edge - x_edges) % ny_;
      i1 = i0;
      j1 = j0 + 1;
    }
    const double a = value(i0, j0);
    const double b = value(i1, j1);
    // a and b are on opposite sides of the level, so b != a.
    const double t = (level_ - a) / (b - a);
    const double xa = x_at(i0), ya = y_at(j0);
    return {xa + t * (x_at(i1) - xa), ya + t * (y_at(j1) - ya)};
  }

  void link(int64_t a, int64_t b) {
    for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
      auto [it, fresh] = crossings_.try_emplace(from);
      if (fresh) it->second.p = crossing_point(from);
      Crossing& c = it->second;
      if (c.degree == 2) throw std::logic_error("contour_lines: a grid edge crossed more than twice");
      c.neighbour[static_cast<size_t>(c.degree++)] = to;
    }
  }

  void march(int64_t i, int64_t j) {
    // Corners in cyclic order; edge k joins corner k and corner k+1.
    const std::array<bool, 4> in{value(i, j) >= level_, value(i + 1, j) >= level_, value(i + 1, j + 1) >= level_,
                                 value(i, j + 1) >= level_};
    const std::array<int64_t, 4> edge{x_edge(i, j), y_edge(i + 1, j), x_edge(i, j + 1), y_edge(i, j)};
    std::array<int64_t, 4> crossed{};
    int n = 0;
    for (size_t k = 0; k < 4; ++k) {
      if (in[k] != in[(k + 1) % 4]) crossed[static_cast<size_t>(n++)] = edge[k];
    }
    if (n == 2) {
      link(crossed[0], crossed[1]);
    } else if (n == 4) {
      const bool centre_in = sample(box_.x_min + (static_cast<double>(i) + 0.5) * dx_,
                                    box_.y_min + (static_cast<double>(j) + 0.5) * dy_) >= level_;
      if (centre_in == in[0]) {
        // Corners 0 and 2 are joined through the centre: cut off corners 1 and 3.
        link(edge[0], edge[1]);
        link(edge[2], edge[3]);
      } else {
        link(edge[3], edge[0]);
        link(edge[1], edge[2]);
      }
    }
  }

  std::vector<Point> walk(int64_t start) {
    std::vector<Point> line;
    int64_t previous = -1;
    int64_t current = start;
    while (true) {
      Crossing& c = crossings_.at(current);
      c.visited = true;
      line.push_back(c.p);
      int64_t next = -1;
      for (int k = 0; k < c.degree; ++k) {
        const int64_t candidate = c.neighbour[static_cast<size_t>(k)];
        if (candidate != previous && !crossings_.at(candidate).visited) {
          next = candidate;
          break;
        }
      }
      if (next < 0) return line;
      previous = current;
      current = next;
    }
  }

  // A level exactly equal to a vertex's value puts crossings of neighbouring
  // edges on the same point; such repeats are dropped, and a line left with
  // no extent is dropped whole.
  static void add(std::vector<std::vector<Point>>& out, std::vector<Point> line, bool closed) {
    auto same = [](const Point& a, const Point& b) { return a.x_m == b.x_m && a.y_m == b.y_m; };
    line.erase(std::unique(line.begin(), line.end(), same), line.end());
    if (closed) {
      while (line.size() > 1 && same(line.front(), line.back())) line.pop_back();
      if (line.size() < 3) return;
      line.push_back(line.front());
    } else if (line.size() < 2) {
      return;
    }
    out.push_back(std::move(line));
  }

  const std::function<double(double, double)>& f_;
  double level_;
  Box box_;
  int64_t nx_ = 0;
  int64_t ny_ = 0;
  double dx_ = 0.0;
  double dy_ = 0.0;
  std::vector<double> values_;
  std::unordered_map<int64_t, Crossing> crossings_;
};

}  // namespace

std::vector<std::vector<Point>> contour_lines(const std::function<double(double x, double y)>& f, double level, Box box,
                                              double cell_m) {
  if (!f) throw std::invalid_argument("contour_lines: no function given");
  Grid grid(f, level, box, cell_m);
  return grid.lines();
}

bool is_closed(const std::vector<Point>& line) {
  return line.size() >= 4 && line.front().x_m == line.back().x_m && line.front().y_m == line.back().y_m;
}

}  // namespace ugv::hostsim::report
