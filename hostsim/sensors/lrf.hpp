#pragma once
// A Hokuyo URG-04LX on its RS-232 line, answering SCIP 2.0.
//
// The mirror turns at 600 rpm: revolution k starts at scan_phase + k · 100 ms
// and step s (0..768, 1024 per turn) is measured at its own instant,
// start + s · 100 ms / 1024, from the vehicle's pose at that instant; only
// steps 44..725 see out of the housing. Front is step 384; a step's bearing in
// the body frame is α = −(s − 384) · 2π/1024 (positive to the right, docs/design.md
// §4), so an obstacle on the right appears at steps below 384.
//
// A range is the exact ray cast plus Gaussian noise (σ 10 mm), rounded to the
// millimetre. Values below 20 are error codes, never ranges:
//   1   nothing reflected: no obstacle within max_range_m, or a return beyond
//       reliable_range_m dropped (probability rising linearly from 0 there to
//       1 at max_range_m: the thesis measured 3.82 m, §7.2.3)
//   19  not measurable: closer than min_range_m, or a step outside 44..725
//
// Commands (SCIP 2.0, C-42-03320B): SCIP2.0, VV, PP, II, BM, QT, RS, SS, TM0/1/2,
// MD/MS (start, end, cluster, interval, number of scans), GD/GS; a command may
// carry ";" + up to 16 string characters, echoed back. Unknown commands get
// status 0E. SS takes 19200, 57600, 115200, 250000, 500000 and 750000 (the
// URG-04LX's RS-232 rates; 38400, which other models have: "04"), replies at
// the old rate and answers at the new one from then on; RS returns to `baud`.
// The sensor boots in SCIP 1.1 unless boots_in_scip2: in that mode
// it answers only the switching command "SCIP2.0" (the SCIP 1.1 command set is
// not modelled). In SCIP 2.0 mode "SCIP2.0" is an undefined command (0E).
//
// MD/MS send each scan when its last requested step has been measured. A scan
// whose data would start while the line is still busy with the previous one is
// skipped (scans_skipped()): at 115200 baud a full 682-step MD scan (~2.1 kB,
// ~185 ms) goes out every other revolution; MS or a narrower range fits 10 Hz.
//
// Faults for driver tests: stall (from at_s the sensor stops mid-stream and
// answers nothing more) and garble (from at_s each byte sent has one bit
// flipped with garble_probability).
#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "hostsim/sensors/uart.hpp"
#include "hostsim/world/rng.hpp"
#include "hostsim/world/world.hpp"

namespace ugv::hostsim::sensors {

struct LrfFault {
  enum class Mode { None, Stall, Garble };
  Mode mode = Mode::None;
  double at_s = 0.0;
  double garble_probability = 0.001;
};

struct LrfParams {
  uint32_t baud = 115200;  // bit rate at power-on (and after RS)
  bool boots_in_scip2 = false;
  double range_sigma_m = 0.010;
  double min_range_m = 0.020;
  double reliable_range_m = 3.8;
  double max_range_m = 4.0;
  double mount_forward_m = 0.0;   // on the vehicle's axis, ahead of its centre
  double scan_phase_s = 0.0;      // start of revolution 0
  double response_latency_s = 0.001;  // command fully received → reply starts
  LrfFault fault;
};

class Urg04lx final : public SerialDevice {
 public:
  static constexpr int kStepsPerRev = 1024;
  static constexpr int kFrontStep = 384;
  static constexpr int kFirstStep = 44;
  static constexpr int kLastStep = 725;
  static constexpr int kMaxStep = 768;
  static constexpr int64_t kRevolutionNs = 100'000'000;
  static constexpr uint32_t kCodeNoReturn = 1;
  static constexpr uint32_t kCodeNotMeasurable = 19;

  // noise and fault are the sensor's own streams (Rng::stream(seed, "lrf"),
  // (seed, "lrf.fault")).
  Urg04lx(const LrfParams& p, const world::WorldView& world, world::Rng noise, world::Rng fault);

  void receive(std::string_view bytes, int64_t t_ns) override;
  void poll(int64_t t_ns, std::vector<uint8_t>& out) override;
  // The same, with the rate each byte went out at (SS and RS change it after
  // their reply), for a line model whose receiver may be at another rate.
  void poll(int64_t t_ns, std::vector<uint8_t>& out, std::vector<uint32_t>& bauds);
  // The same, as a receiver set to receiver_baud takes the bytes: those sent
  // at another rate are framing errors, returned and not appended.
  uint64_t poll_at(int64_t t_ns, uint32_t receiver_baud, std::vector<uint8_t>& out);
  uint32_t baud() const override { return uart_.baud(); }

  // α of a step (body frame, positive right).
  static double step_bearing_rad(int step);
  // Offset of a step's measurement from its revolution's start.
  static double step_offset_s(int step) { return step * 0.1 / kStepsPerRev; }

  bool scip2() const { return scip2_; }
  bool laser_on() const { return laser_on_; }
  uint64_t scans_sent() const { return scans_sent_; }
  uint64_t scans_skipped() const { return scans_skipped_; }
  uint64_t bytes_garbled() const { return bytes_garbled_; }
  // The last complete revolution's values (mm or error code) by step, with the
  // revolution's index; nothing before the first revolution has ended.
  const std::array<uint32_t, kMaxStep + 1>& last_revolution() const { return last_; }
  std::optional<int64_t> last_revolution_index() const { return last_rev_; }

 private:
  struct Pending {
    std::string line;
    int64_t t_ns;  // when its terminator arrived
  };
  struct Stream {
    bool three_chars;  // MD (3) or MS (2)
    int start, end, cluster, interval, total;
    int sent = 0;
    std::string echo_head;  // "MDsssseeeeccs"
    std::string tag;        // ";..." or empty
    int64_t next_rev;       // next revolution that may be sent
  };

  int64_t rev_start_ns(int64_t rev) const;
  // step_time_ns less the revolution's start, for steps 0 .. kMaxStep + 1 (the
  // instant a stream that ends at kMaxStep is ready).
  std::array<int64_t, kMaxStep + 2> step_offset_ns_{};
  int64_t step_time_ns(int64_t rev, int step) const;
  int64_t stream_ready_ns() const;
  void advance_to(int64_t t_ns);
  void measure_until(int64_t t_ns);
  uint32_t measure(int step, int64_t t_ns);
  uint32_t measure_in_view(int step, int64_t t_ns);  // a world other than the simulation's
  // A step that follow_anchor gave d for, its ray cast.
  uint32_t cast_in_motion(int step, int64_t t_ns, double d);
  void end_revolution();
  void send_scan(int64_t t_ns);
  void execute(const std::string& line, int64_t t_ns);
  void send(std::string_view text, int64_t t_ns);
  std::string timestamp_line(int64_t t_ns) const;
  // The data block of a range reply (encoded ranges in lines with their sums).
  void append_range_block(std::string& out, const std::array<uint32_t, kMaxStep + 1>& values, int start, int end,
                          int cluster, bool three_chars);
  static std::string info_line(const std::string& text);

  LrfParams p_;
  const world::WorldView& world_;
  const world::World* world_fast_;  // the same, when it is the simulation's world (calls without a vtable)
  world::Rng noise_;
  world::Rng fault_rng_;
  UartTx uart_;
  bool scip2_;
  bool laser_on_ = false;
  bool time_adjust_ = false;
  bool stalled_ = false;
  int64_t timer_zero_ns_ = 0;
  std::string rx_line_;
  std::deque<Pending> pending_;
  std::optional<Stream> stream_;
  std::deque<std::string> pending_gd_;  // GD/GS lines waiting for a revolution with the laser on

  int64_t cur_rev_ = 0;
  int next_step_ = 0;  // next step of cur_rev_ to measure
  bool cur_laser_all_on_ = true;
  // The range a ray from the pose at bearing θ + α reads, given cos θ and sin θ.
  uint32_t range_along(int step, const msg::Pose& pose, double cos_heading, double sin_heading);
  std::array<double, kMaxStep + 1> alpha_{}, cos_alpha_{}, sin_alpha_{};
  // cos θ and sin θ of each step's heading: exact at an anchor heading, and
  // within kAnchorSpanRad of it a rotation by the difference (whose sine and
  // cosine are short series), so that most steps need no sine or cosine call.
  // The result is the library's to within about an ulp.
  void heading_trig(double heading_rad, double& c, double& s);
  // The anchor heading_trig would use for heading_rad (moved there when it is
  // too far), and the difference to it; the steps whose rays are not cast
  // move it too, so that the ones cast get the same figures.
  double follow_anchor(double heading_rad);
  void move_anchor(double heading_rad);
  void rotate_anchor(double d, double& c, double& s) const;
  static constexpr double kAnchorSpanRad = 0.01;
  double anchor_heading_rad_ = 0.0, anchor_cos_ = 1.0, anchor_sin_ = 0.0;

  // With the simulation's world: the pose over the current tick, and which
  // rays can meet a cylinder while the vehicle stays within kConeSlackM of
  // where that was worked out. A ray that surely misses every cylinder reads
  // "no return" without being cast, as it would when cast.
  void follow_motion(int64_t t_ns);
  // No obstacle of the simulation's world within the laser's range of the
  // vehicle at (x, y) (and no walls): every ray misses, none need be cast.
  bool all_out_of_reach(double x_m, double y_m) const;
  void aim_cones(const msg::Pose& at);
  bool cones_hold(const world::TickMotion& m) const;
  bool misses_every_cylinder(int step, double heading_rad) const;
  // all_out_of_reach near (cone_x_m_, cone_y_m_): true everywhere, false
  // everywhere, or to be worked out at each step.
  enum class Reach { None, Some, Unsure };
  struct Cone {
    double bearing_rad;
    double half_width_rad;  // negative: out of range; above π: around the vehicle
    // For the current tick: its first heading less the bearing, and the half
    // width widened by the tick's turn (every heading of the tick is within it).
    double tick_offset_rad = 0.0;
    double tick_half_width_rad = 0.0;
  };
  // No step of the current tick can move the anchor, and the ray of `step`
  // misses every cone at any heading of the tick: it reads no return, and
  // follow_anchor would change nothing.
  bool misses_all_tick(int step) const;
  bool anchor_holds_for_tick_ = false;
  static constexpr double kConeSlackM = 0.02;
  world::TickMotion motion_{};
  bool cones_valid_ = false;
  bool casts_all_ = false;  // walls: every ray is cast
  Reach reach_ = Reach::Unsure;
  double cone_x_m_ = 0.0, cone_y_m_ = 0.0;
  std::vector<Cone> cones_;
  int64_t phase_ns_, latency_ns_, fault_ns_;
  std::array<uint32_t, kMaxStep + 1> cur_{};
  std::array<uint32_t, kMaxStep + 1> last_{};
  std::optional<int64_t> last_rev_;
  bool last_laser_all_on_ = false;

  uint64_t scans_sent_ = 0, scans_skipped_ = 0, bytes_garbled_ = 0;
  std::string reply_, garbled_;  // reused between replies
};

}  // namespace ugv::hostsim::sensors
