// master_node_pil.elf: the master node on the Cortex-M3 in the loop of the host
// simulation (`ugv pil`). The scenario's configuration, the CAN frames of the bus,
// the encoder counts and the ticks come from the host over the PIL link on UART0;
// the node's CAN frames, the four PWM duties, trace records, a probe of its state
// (for the run's report and plots) and its slot statistics go back. Same node
// code as master_node.elf.
#include "boards/pil/master_params.hpp"
#include "boards/qemu_mps2_an385/pil_board.hpp"
#include "nodes/master/master_node.hpp"
#include "runtime/text.hpp"

namespace board = ugv::boards::mps2::pil_board;
namespace pil = ugv::boards::pil;
namespace master = ugv::nodes::master;
namespace msg = ugv::msg;

namespace {
char g_status[160];  // the status line leaves in pieces of this size

msg::EncoderCounts g_encoders{};
msg::PwmDuty g_duty{};
bool g_duty_written = false;

bool read_encoders(void*, msg::EncoderCounts& counts) {
  counts = g_encoders;  // the host sends them every tick: always fresh
  return true;
}
void write_pwm(void*, const msg::PwmDuty& duty) {
  g_duty = duty;
  g_duty_written = true;
}

void send_tracks() {
  const ugv::mapper::TrackTable& t = master::mapper().tracks();
  for (uint8_t i = 0; i < t.size(); ++i) {
    const ugv::mapper::Track& k = t.track(i);
    pil::Writer w(pil::ToHost::Track);
    w.f32(k.x_m).f32(k.y_m).f32(k.r_m).u16(k.hits).u8(k.confirmed ? 1 : 0);
    board::send(w);
  }
}

void send_probe() {
  const msg::Pose& est = master::dead_reckoning().pose();
  pil::Writer w(pil::ToHost::Probe);
  w.f64(est.x_m).f64(est.y_m).f64(est.heading_rad);
  w.f64(master::virtual_target().position().x()).f64(master::virtual_target().position().y());
  w.f64(master::follower().command().heading_rad).f64(master::follower().command().speed_mps);
  w.u8(static_cast<uint8_t>(master::follower().state())).u8(master::mapper().tracks().size());
  board::send(w);
  send_tracks();
}

void send_points() {
  const ugv::mapper::ScanPoints& pts = master::mapper().last_points();
  uint16_t i = 0;
  while (i < pts.count) {
    pil::Writer w(pil::ToHost::Points);
    for (; i < pts.count && w.room() >= 8; ++i) {
      if (pts.is_valid(i)) w.f32(static_cast<float>(pts.x_m(i))).f32(static_cast<float>(pts.y_m(i)));
    }
    board::send(w);
  }
}

void report() {
  board::send_slot_stats(master::scheduler());
  const master::Counters c = master::counters();
  const uint32_t values[] = {c.scans_received, c.scans_dropped, c.scans_unusable, c.scans_mapped,
                             c.compass_samples, c.gps_fixes,    c.can_rx_overflows, c.can_dropped,
                             master::follower().traps(), master::follower().side_switches(),
                             static_cast<uint32_t>(master::follower().state())};
  for (uint8_t i = 0; i < sizeof values / sizeof values[0]; ++i) board::send_counter(i + 1, values[i]);
  send_tracks();
  const ugv::ptem::Ptem& field = master::mapper().ptem();
  for (uint8_t i = 0; i < field.size(); ++i) {
    const ugv::ptem::Gaussian& g = field.gaussian(i);
    pil::Writer w(pil::ToHost::Gaussian);
    w.f64(g.mu_x_m).f64(g.mu_y_m).f64(g.rho_m);
    board::send(w);
  }
  ugv::rt::Text out(g_status, sizeof g_status);
  master::format_status(out);
  board::send_text(pil::ToHost::Text, out.c_str());
  board::report_done();
}
// The Config (1.5 KiB) lives on the stack while the host configures the node
// and it starts, as in master_node.elf; the slots later have that stack.
__attribute__((noinline)) uint32_t configure_and_start() {
  master::Config config{};  // the host sends every vehicle parameter and the mission
  for (;;) {
    const pil::Decoder& d = board::receive();
    pil::Reader r = d.reader();
    if (static_cast<pil::ToNode>(d.type()) == pil::ToNode::Param) {
      const uint8_t id = r.u8();
      const uint8_t index = r.u8();
      const double value = r.f64();
      if (!pil::set_master_param(config, static_cast<pil::MasterParam>(id), index, value)) {
        board::fault("master: parameter refused (unknown id, index or count)");
      }
    } else if (static_cast<pil::ToNode>(d.type()) == pil::ToNode::Start) {
      const uint32_t first = r.u32();
      board::install_trace();
      master::start(first, board::can_port(), master::Board{nullptr, &read_encoders, &write_pwm}, config);
      board::flush_trace();
      pil::Writer w(pil::ToHost::Started);
      w.u32(first);
      board::send(w);
      return first;
    } else {
      board::fault("master: not started yet");
    }
  }
}
}  // namespace

int main() {
  board::init(board::Node::Master, master::slot_count());
  configure_and_start();
  uint32_t mapped_seen = 0;
  for (;;) {
    const pil::Decoder& d = board::receive();
    pil::Reader r = d.reader();
    switch (static_cast<pil::ToNode>(d.type())) {
      case pil::ToNode::CanRx: {
        ugv::can::CanFrame f;
        f.id = r.u16();
        f.dlc = r.u8();
        for (uint8_t i = 0; i < f.dlc && i < ugv::can::kMaxDlc; ++i) f.data[i] = r.u8();
        f.time_us = r.u32();
        if (r.overrun() || !ugv::can::valid(f)) {
          board::fault("master: malformed CAN frame");
          break;
        }
        master::can_rx().push(f);
        break;
      }
      case pil::ToNode::Encoders:
        g_encoders.left = r.u16();
        g_encoders.right = r.u16();
        break;
      case pil::ToNode::Tick: {
        const uint32_t tick = r.u32();
        board::begin_tick(r.u8());
        const uint8_t flags = r.u8();
        g_duty_written = false;
        master::run_tick(tick, tick);
        board::flush_can();
        if (g_duty_written) {
          pil::Writer w(pil::ToHost::Pwm);
          for (double duty : g_duty.duty) w.f64(duty);
          board::send(w);
        }
        board::flush_trace();
        const uint32_t mapped = master::mapper().stats().scans_mapped;
        if ((flags & pil::kTickPoints) != 0 && mapped != mapped_seen) send_points();
        mapped_seen = mapped;
        if ((flags & pil::kTickProbe) != 0) send_probe();
        const bool done = master::waypoints().state() == ugv::guidance::WaypointsState::Done;
        const bool stopped = master::controller().state() == ugv::controller::TankControllerState::Stopped;
        pil::Writer w(pil::ToHost::TickDone);
        w.u32(tick).u32(board::trace_dropped());
        w.u8(static_cast<uint8_t>((done ? pil::kDoneWaypointsDone : 0) | (stopped ? pil::kDoneControllerStopped : 0)));
        w.u32(mapped).u8(static_cast<uint8_t>(master::waypoints().status().index));
        board::send(w);
        break;
      }
      case pil::ToNode::Report:
        report();
        break;
      default:
        board::fault("master: message it does not take");
        break;
    }
  }
}
