// gps_lrf_node_pil.elf: the gps_lrf node on the Cortex-M3 in the loop of the host
// simulation (`ugv pil`). The GPS and LRF bytes and the ticks come from the host
// over the PIL link on UART0; the SCIP commands for the LRF, the LRF line's bit
// rate (set by the node's driver), the CAN frames, trace records and slot
// statistics go back. Same node code as gps_lrf_node.elf.
#include "boards/qemu_mps2_an385/pil_board.hpp"
#include "nodes/gps_lrf/gps_lrf_node.hpp"
#include "runtime/text.hpp"

namespace board = ugv::boards::mps2::pil_board;
namespace pil = ugv::boards::pil;
namespace node = ugv::nodes::gps_lrf;

namespace {
char g_status[320];
uint32_t g_lrf_baud = 0;
bool g_lrf_baud_set = false;

void send_lrf_line() {
  if (g_lrf_baud_set) {
    pil::Writer w(pil::ToHost::Baud);
    w.u8(static_cast<uint8_t>(pil::Port::Lrf)).u32(g_lrf_baud);
    board::send(w);
    g_lrf_baud_set = false;
  }
  while (!node::lrf_tx().empty()) {
    pil::Writer w(pil::ToHost::Bytes);
    w.u8(static_cast<uint8_t>(pil::Port::Lrf));
    uint8_t b;
    while (w.room() > 0 && node::lrf_tx().pop(b)) w.u8(b);
    board::send(w);
  }
}
}  // namespace

int main() {
  board::init(board::Node::GpsLrf, node::slot_count());
  for (;;) {
    const pil::Decoder& d = board::receive();
    pil::Reader r = d.reader();
    switch (static_cast<pil::ToNode>(d.type())) {
      case pil::ToNode::Start: {
        const uint32_t first = r.u32();
        node::Config config;
        config.lrf_bitrate = {nullptr, [](void*, uint32_t bitrate) {
                                g_lrf_baud = bitrate;
                                g_lrf_baud_set = true;
                              }};
        board::install_trace();
        node::start(first, board::can_port(), config);
        board::flush_trace();
        send_lrf_line();
        pil::Writer w(pil::ToHost::Started);
        w.u32(first);
        board::send(w);
        break;
      }
      case pil::ToNode::Bytes: {
        const pil::Port port = static_cast<pil::Port>(r.u8());
        const size_t n = r.left();
        const uint8_t* p = r.here();
        if (port == pil::Port::Gps) {
          for (size_t i = 0; i < n; ++i) node::gps_rx().push(p[i]);
        } else if (port == pil::Port::Lrf) {
          for (size_t i = 0; i < n; ++i) node::lrf_rx().push(p[i]);
        } else {
          board::fault("gps_lrf: bytes for a port it does not have");
        }
        break;
      }
      case pil::ToNode::Tick: {
        const uint32_t tick = r.u32();
        board::begin_tick(r.u8());
        node::run_tick(tick, tick);
        board::flush_can();
        send_lrf_line();
        board::flush_trace();
        pil::Writer w(pil::ToHost::TickDone);
        w.u32(tick).u32(board::trace_dropped());
        board::send(w);
        break;
      }
      case pil::ToNode::Report: {
        board::send_slot_stats(node::scheduler());
        const node::Counters c = node::counters();
        board::send_counter(1, c.scans_sent);
        board::send_counter(2, c.scans_refused);
        board::send_counter(3, c.nmea_rejected);
        board::send_counter(4, c.scip_errors);
        board::send_counter(5, c.can_dropped);
        board::send_counter(6, c.gps_overflows + c.lrf_overflows);
        ugv::rt::Text out(g_status, sizeof g_status);
        node::format_status(out);
        board::send_text(pil::ToHost::Text, out.c_str());
        board::report_done();
        break;
      }
      default:
        board::fault("gps_lrf: message it does not take");
        break;
    }
  }
}
