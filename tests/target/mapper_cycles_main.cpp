// mapper_cycles.elf: what each stage of the mapper costs on the Cortex-M3, in
// instructions. Under QEMU with -icount shift=0 an instruction takes 1 ns of
// virtual time, and CMSDK timer 1 (25 MHz) counts every 40 of them, so the
// figures are deterministic to 40 instructions and do not depend on the host.
//
// The scene: the vehicle drives at 0.4 m/s while turning at 30 deg/s (the
// poses move under every return), with two cylinders and a wall in view, the
// rest of the field beyond the laser's range. Twelve scans are mapped in turn;
// the image prints each stage's worst and mean cost, checks them against the
// budgets below and exits 1 if one is exceeded, or if the cylinders are not
// mapped where they stand (a fast stage that maps wrong is no use).
#include <cmath>
#include <cstdint>

#include "boards/qemu_mps2_an385/board.hpp"
#include "machines/mapper/clusters.hpp"
#include "machines/mapper/scan_points.hpp"
#include "machines/mapper/tracks.hpp"
#include "machines/pose_history/pose_history.hpp"
#include "machines/ptem/ptem.hpp"
#include "msg/units.hpp"

namespace mps2 = ugv::boards::mps2;
namespace mapper = ugv::mapper;
namespace msg = ugv::msg;
namespace ph = ugv::pose_history;

namespace {

// Per-scan budgets in instructions (25 MHz: 25 000 instructions a millisecond;
// at 10 scans a second 100 000 instructions a scan are 4 % of the core): the
// worst measured on this scene plus 50 %, as the slot budgets. Measured: the
// transform 76 960, clusters 152 040 (segmentation 32 640 of them), tracks
// 24 560, the PTEM 112 440 (three Gaussians solved afresh).
constexpr uint32_t kTransformBudget = 116000;
constexpr uint32_t kClustersBudget = 230000;
constexpr uint32_t kTracksBudget = 37000;
constexpr uint32_t kPtemBudget = 170000;

struct TimerRegs {
  volatile uint32_t ctrl, value, reload, intstatus;
};
TimerRegs& timer1() { return *reinterpret_cast<TimerRegs*>(0x40001000u); }
constexpr uint32_t kInstructionsPerCount = 40;

uint32_t counts() { return 0xFFFFFFFFu - timer1().value; }

void put(const char* s) { mps2::console_write(s); }
void put_u(uint32_t v) {
  char buf[12];
  int n = 0;
  do {
    buf[n++] = static_cast<char>('0' + v % 10u);
    v /= 10u;
  } while (v != 0u);
  char out[12];
  for (int i = 0; i < n; ++i) out[i] = buf[n - 1 - i];
  out[n] = '\0';
  put(out);
}
// Millimetres with sign.
void put_mm(double m) {
  const long mm = std::lround(m * 1000.0);
  if (mm < 0) put("-");
  put_u(static_cast<uint32_t>(mm < 0 ? -mm : mm));
}

struct Cylinder {
  double x_m, y_m, r_m;
};
constexpr Cylinder kCylinders[] = {{1.6, 0.5, 0.127}, {2.4, -0.9, 0.2}};
// A wall: x = kWallX from y = -2.2 to y = -1.2 (ahead, to the left).
constexpr double kWallX = 2.8;

// The vehicle at time t: from (0, 0) heading 0.1 rad, 0.4 m/s, turning 30 deg/s
// to the right (a circle of radius 0.76 m).
constexpr double kSpeed = 0.4;
constexpr double kTurn = 30.0 * 3.14159265358979323846 / 180.0;
void vehicle_at(double t_s, double& x, double& y, double& h) {
  h = 0.1 + kTurn * t_s;
  const double R = kSpeed / kTurn;
  x = R * (std::sin(h) - std::sin(0.1));
  y = R * (std::cos(0.1) - std::cos(h));
}

// Deterministic noise of about 6 mm (a sum of two uniforms, scaled).
uint32_t g_lcg = 12345u;
double noise_m() {
  g_lcg = g_lcg * 1664525u + 1013904223u;
  const double a = (g_lcg >> 8) * (1.0 / 16777216.0);
  g_lcg = g_lcg * 1664525u + 1013904223u;
  const double b = (g_lcg >> 8) * (1.0 / 16777216.0);
  return (a + b - 1.0) * 0.015;
}

void make_scan(msg::Scan& s, uint32_t start_us) {
  s.start_us = start_us;
  s.first_step = msg::kFirstMeasurableStep;
  s.last_step = msg::kLastMeasurableStep;
  s.cluster_count = 1;
  s.count = msg::kMaxReturns;
  for (uint16_t i = 0; i < s.count; ++i) {
    const double step = s.first_step + i;
    double x, y, h;
    vehicle_at((start_us + step * 100000.0 / 1024.0) * 1e-6, x, y, h);
    const double b = h - (step - 384.0) * 2.0 * 3.14159265358979323846 / 1024.0;
    const double dx = std::cos(b), dy = std::sin(b);
    double best = 1e9;
    for (const Cylinder& c : kCylinders) {
      const double ox = x - c.x_m, oy = y - c.y_m;
      const double p = dx * ox + dy * oy;
      const double disc = p * p - (ox * ox + oy * oy - c.r_m * c.r_m);
      if (disc < 0.0) continue;
      const double t = -p - std::sqrt(disc);
      if (t > 0.0 && t < best) best = t;
    }
    if (dx > 1e-6) {
      const double t = (kWallX - x) / dx;
      const double wy = y + t * dy;
      if (t > 0.0 && wy > -2.2 && wy < -1.2 && t < best) best = t;
    }
    if (best > 3.9) {
      s.range_mm[i] = 0;  // no echo
    } else {
      s.range_mm[i] = static_cast<uint16_t>(std::lround((best + noise_m()) * 1000.0));
    }
  }
}

struct Stage {
  const char* name;
  uint32_t budget;
  uint32_t worst = 0;
  uint64_t sum = 0;
  uint32_t runs = 0;
  void add(uint32_t c) {
    const uint32_t instr = c * kInstructionsPerCount;
    if (instr > worst) worst = instr;
    sum += instr;
    ++runs;
  }
};

ph::PoseHistoryBuffer<64> g_history;
msg::Scan g_scan;
mapper::ScanPoints g_points;
mapper::Observation g_obs[24];
mapper::TrackTable g_tracks;
ugv::ptem::Ptem g_ptem;

}  // namespace

int main() {
  mps2::init(1000);
  TimerRegs& t = timer1();
  t.ctrl = 0;
  t.reload = 0xFFFFFFFFu;
  t.value = 0xFFFFFFFFu;
  t.ctrl = 0x1;  // enable, no interrupt
  put("mapper stages on Cortex-M3 (instructions, QEMU -icount shift=0)\n");

  Stage stages[] = {{"transform", kTransformBudget},
                    {"clusters", kClustersBudget},
                    {"(segments)", kClustersBudget},  // part of clusters, shown alone
                    {"tracks", kTracksBudget},
                    {"ptem", kPtemBudget}};
  const mapper::TransformConfig transform{};
  const mapper::ClusterConfig cluster{};
  uint32_t pose_us = 0;
  uint16_t last_obs = 0;
  for (int k = 0; k < 12; ++k) {
    const uint32_t start_us = 200000u + static_cast<uint32_t>(k) * 100000u;
    // Dead reckoning's poses every 10 ms up to past the scan's end.
    for (; pose_us <= start_us + 110000u; pose_us += 10000u) {
      double x, y, h;
      vehicle_at(pose_us * 1e-6, x, y, h);
      ph::PoseRecord p;
      p.t_us = pose_us;
      p.x_m = static_cast<float>(x);
      p.y_m = static_cast<float>(y);
      p.heading_rad = static_cast<float>(msg::wrap_pi(h));
      p.speed_mps = static_cast<float>(kSpeed);
      g_history.push(p);
    }
    make_scan(g_scan, start_us);

    uint32_t c0 = counts();
    const mapper::TransformStatus ts = mapper::transform_scan(g_scan, g_history, transform, g_points);
    uint32_t c1 = counts();
    stages[0].add(c1 - c0);
    if (ts != mapper::TransformStatus::Ok) {
      put("transform failed\n");
      mps2::exit(1);
    }
    mapper::ClusterStats cs;
    c0 = counts();
    const uint16_t n = mapper::breakpoint_observations(g_scan, g_points, cluster, g_obs, 24, cs);
    c1 = counts();
    stages[1].add(c1 - c0);
    last_obs = n;
    {
      mapper::Segment segs[96];
      uint16_t dropped = 0;
      c0 = counts();
      mapper::segment_scan(g_scan, g_points, cluster.segment, segs, 96, dropped);
      c1 = counts();
      stages[2].add(c1 - c0);
    }
    c0 = counts();
    g_tracks.update(g_obs, n, g_scan, g_points);
    c1 = counts();
    stages[3].add(c1 - c0);
    c0 = counts();
    g_ptem.clear();
    for (uint8_t i = 0; i < g_tracks.size(); ++i) {
      const mapper::Track& tr = g_tracks.track(i);
      if (tr.confirmed) g_ptem.add(Eigen::Vector2d(tr.x_m, tr.y_m), tr.r_m + 0.35);
    }
    c1 = counts();
    stages[4].add(c1 - c0);
  }

  bool ok = true;
  put("stage      worst      mean       budget\n");
  for (const Stage& s : stages) {
    put(s.name);
    put(": worst ");
    put_u(s.worst);
    put(" mean ");
    put_u(static_cast<uint32_t>(s.sum / (s.runs ? s.runs : 1)));
    put(" budget ");
    put_u(s.budget);
    if (s.worst > s.budget) {
      put("  OVER");
      ok = false;
    }
    put("\n");
  }
  put("points placed in the last scan: ");
  put_u(g_points.valid);
  put(", observations: ");
  put_u(last_obs);
  put("\n");

  // Each cylinder must be a confirmed track within 2 cm, radius within 2 cm.
  for (const Cylinder& c : kCylinders) {
    bool found = false;
    for (uint8_t i = 0; i < g_tracks.size(); ++i) {
      const mapper::Track& tr = g_tracks.track(i);
      const double ex = tr.x_m - c.x_m, ey = tr.y_m - c.y_m;
      if (!tr.confirmed || tr.wall || std::sqrt(ex * ex + ey * ey) > 0.02 ||
          std::fabs(tr.r_m - c.r_m) > 0.02) {
        continue;
      }
      found = true;
      put("cylinder mapped: centre error x ");
      put_mm(ex);
      put(" mm, y ");
      put_mm(ey);
      put(" mm, radius error ");
      put_mm(tr.r_m - c.r_m);
      put(" mm\n");
    }
    if (!found) {
      put("a cylinder was not mapped within 2 cm\n");
      ok = false;
    }
  }
  put(ok ? "mapper cycles: PASS\n" : "mapper cycles: FAIL\n");
  return ok ? 0 : 1;
}
