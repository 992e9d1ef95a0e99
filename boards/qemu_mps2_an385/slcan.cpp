#include "boards/qemu_mps2_an385/slcan.hpp"

#include <new>

#include "boards/qemu_mps2_an385/board.hpp"
#include "runtime/ring.hpp"

namespace ugv::boards::mps2 {
namespace {

// Constructed by slcan_port(): a union keeps the ring (it has a vtable) out of
// .data, which would cost its bytes twice (flash image and RAM).
union TxStorage {
  constexpr TxStorage() : none{} {}
  ~TxStorage() {}
  char none;
  rt::Ring<uint8_t, 128> ring;
} g_tx_storage;
rt::Ring<uint8_t, 128>& g_tx = g_tx_storage.ring;
unsigned g_uart = 0;
uint32_t g_frames = 0;

bool try_send(void*, const can::CanFrame& frame) {
  char line[slcan::kMaxLine];
  const size_t n = slcan::format(frame, line);
  if (n == 0 || g_tx.size() + n > 128) return false;
  for (size_t i = 0; i < n; ++i) g_tx.push(static_cast<uint8_t>(line[i]));
  ++g_frames;
  return true;
}

}  // namespace

can::CanPort slcan_port(unsigned uart, uint32_t baud) {
  g_uart = uart;
  uart_init(uart, baud, nullptr, nullptr);
  new (&g_tx) rt::Ring<uint8_t, 128>();
  return can::CanPort{nullptr, &try_send};
}

void slcan_drain(size_t max_bytes) {
  uint8_t chunk[32];
  while (max_bytes > 0) {
    size_t n = 0;
    while (n < sizeof chunk && n < max_bytes && g_tx.pop(chunk[n])) ++n;
    if (n == 0) return;
    uart_write(g_uart, chunk, n);
    max_bytes -= n;
  }
}

uint32_t slcan_frames_written() { return g_frames; }

}  // namespace ugv::boards::mps2
