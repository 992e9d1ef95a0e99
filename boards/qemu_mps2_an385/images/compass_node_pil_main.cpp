// compass_node_pil.elf: the compass node on the Cortex-M3 in the loop of the host
// simulation (`ugv pil`). The compass's bytes and the ticks come from the host
// over the PIL link on UART0; the node's CAN frames, trace records and slot
// statistics go back. Same node code as compass_node.elf.
#include "boards/qemu_mps2_an385/pil_board.hpp"
#include "boards/pil/pil_params.hpp"
#include "nodes/compass/compass_node.hpp"
#include "runtime/text.hpp"

namespace board = ugv::boards::mps2::pil_board;
namespace pil = ugv::boards::pil;
namespace compass = ugv::nodes::compass;

namespace {
char g_status[320];
compass::Config g_config;
}  // namespace

int main() {
  board::init(board::Node::Compass, compass::slot_count());
  for (;;) {
    const pil::Decoder& d = board::receive();
    pil::Reader r = d.reader();
    switch (static_cast<pil::ToNode>(d.type())) {
      case pil::ToNode::Param: {
        const uint8_t id = r.u8();
        r.u8();
        const double value = r.f64();
        if (id == static_cast<uint8_t>(pil::CompassParam::VariationDeg)) {
          g_config.variation_deg = value;
        } else {
          board::fault("compass: unknown parameter");
        }
        break;
      }
      case pil::ToNode::Start: {
        const uint32_t first = r.u32();
        board::install_trace();
        compass::start(first, board::can_port(), g_config);
        board::flush_trace();
        pil::Writer w(pil::ToHost::Started);
        w.u32(first);
        board::send(w);
        break;
      }
      case pil::ToNode::Bytes: {
        if (static_cast<pil::Port>(r.u8()) != pil::Port::Compass) {
          board::fault("compass: bytes for a port it does not have");
          break;
        }
        const size_t n = r.left();
        const uint8_t* p = r.here();
        for (size_t i = 0; i < n; ++i) compass::uart_rx().push(p[i]);
        break;
      }
      case pil::ToNode::Tick: {
        const uint32_t tick = r.u32();
        board::begin_tick(r.u8());
        compass::run_tick(tick, tick);
        board::flush_can();
        board::flush_trace();
        pil::Writer w(pil::ToHost::TickDone);
        w.u32(tick).u32(board::trace_dropped());
        board::send(w);
        break;
      }
      case pil::ToNode::Report: {
        board::send_slot_stats(compass::scheduler());
        ugv::rt::Text out(g_status, sizeof g_status);
        compass::format_status(out);
        board::send_text(pil::ToHost::Text, out.c_str());
        board::report_done();
        break;
      }
      default:
        board::fault("compass: message it does not take");
        break;
    }
  }
}
