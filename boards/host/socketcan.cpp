#include "boards/host/socketcan.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace ugv::boards::host {
namespace {

[[noreturn]] void fail(const std::string& interface, const std::string& what) {
  throw std::runtime_error("CAN interface " + interface + ": " + what);
}

std::string socket_failure(int err) {
  if (err == EAFNOSUPPORT || err == EPROTONOSUPPORT) {
    return "this kernel has no CAN support (modules can, can-raw; vcan for a virtual bus)";
  }
  return std::string("cannot open a CAN socket: ") + std::strerror(err);
}

}  // namespace

struct SocketCan::Batch {
  static constexpr unsigned kFrames = 32;
  can_frame frames[kFrames];
  iovec iov[kFrames];
  alignas(cmsghdr) char control[kFrames][CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(uint32_t))];
  mmsghdr msgs[kFrames];
  unsigned count = 0;
  unsigned next = 0;
};

std::vector<can::IdFilter> message_map_filters(can::Node node) {
  std::vector<can::IdFilter> filters;
  for (const can::Message& m : can::kMessages) {
    if ((m.receivers & can::node_bit(node)) != 0) filters.push_back({m.id, can::CanRx::kExactId});
  }
  return filters;
}

std::string SocketCan::unavailable_reason(const std::string& interface) {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return socket_failure(errno);
  std::string reason;
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface.c_str(), IFNAMSIZ - 1);
  if (interface.size() >= IFNAMSIZ) {
    reason = "name longer than " + std::to_string(IFNAMSIZ - 1) + " characters";
  } else if (ioctl(fd, SIOCGIFINDEX, &ifr) != 0) {
    reason = "no such interface (ip link add dev " + interface + " type vcan, or plug in the adapter)";
  } else if (ioctl(fd, SIOCGIFFLAGS, &ifr) != 0 || (ifr.ifr_flags & IFF_UP) == 0) {
    reason = "interface is down (ip link set " + interface + " up type can bitrate 500000)";
  }
  ::close(fd);
  return reason;
}

SocketCan::SocketCan(const std::string& interface, const std::vector<can::IdFilter>& filters)
    : interface_(interface) {
  const std::string why = unavailable_reason(interface);
  if (!why.empty()) fail(interface, why);
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) fail(interface, socket_failure(errno));
  auto fail_closed = [this](const std::string& what) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    fail(interface_, what + ": " + std::strerror(e));
  };
  if (!filters.empty()) {
    std::vector<can_filter> k(filters.size());
    for (size_t i = 0; i < filters.size(); ++i) {
      // Standard frames only: the IDE bit is part of the comparison.
      k[i].can_id = filters[i].id & CAN_SFF_MASK;
      k[i].can_mask = (filters[i].mask & CAN_SFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, k.data(), static_cast<socklen_t>(k.size() * sizeof k[0])) != 0) {
      fail_closed("cannot set the acceptance filters");
    }
  }
  can_err_mask_t errors = CAN_ERR_MASK;
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors) != 0) {
    fail_closed("cannot receive error frames");
  }
  const int on = 1;
  if (setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) != 0) fail_closed("no receive timestamps");
  if (setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) != 0) fail_closed("no drop counter");
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd_, SIOCGIFINDEX, &ifr) != 0) fail_closed("no such interface");
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) fail_closed("cannot bind");
}

SocketCan::~SocketCan() {
  if (fd_ >= 0) ::close(fd_);
}

bool SocketCan::try_send(const can::CanFrame& f) {
  if (!can::valid(f)) return false;
  can_frame k{};
  k.can_id = f.id & CAN_SFF_MASK;
  k.can_dlc = f.dlc;
  std::memcpy(k.data, f.data, f.dlc);
  const ssize_t n = ::write(fd_, &k, sizeof k);
  if (n == static_cast<ssize_t>(sizeof k)) {
    ++counters_.sent;
    return true;
  }
  if (n < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
    ++counters_.tx_backpressure;
    return false;
  }
  fail(interface_, std::string("send: ") + (n < 0 ? std::strerror(errno) : "short write"));
}

void SocketCan::count_error(uint32_t id, const uint8_t* data) {
  ++counters_.error_frames;
  if ((id & CAN_ERR_BUSOFF) != 0) ++counters_.bus_off;
  if ((id & CAN_ERR_CRTL) != 0 && data[1] != 0) ++counters_.controller_errors;
  if ((id & CAN_ERR_ACK) != 0) ++counters_.no_ack;
  if ((id & CAN_ERR_PROT) != 0) ++counters_.bus_errors;
}

bool SocketCan::fill_batch() {
  Batch& b = *batch_;
  for (unsigned i = 0; i < Batch::kFrames; ++i) {
    b.iov[i] = iovec{&b.frames[i], sizeof(can_frame)};
    b.msgs[i] = mmsghdr{};
    b.msgs[i].msg_hdr.msg_iov = &b.iov[i];
    b.msgs[i].msg_hdr.msg_iovlen = 1;
    b.msgs[i].msg_hdr.msg_control = b.control[i];
    b.msgs[i].msg_hdr.msg_controllen = sizeof b.control[i];
  }
  const int n = recvmmsg(fd_, b.msgs, Batch::kFrames, MSG_DONTWAIT, nullptr);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return false;
    fail(interface_, std::string("receive: ") + std::strerror(errno));
  }
  b.count = static_cast<unsigned>(n);
  b.next = 0;
  return n > 0;
}

bool SocketCan::receive(can::CanFrame& out, int64_t& time_ns) {
  if (!batch_) batch_ = std::make_unique<Batch>();
  Batch& b = *batch_;
  for (;;) {
    if (b.next >= b.count && !fill_batch()) return false;
    const unsigned i = b.next++;
    const can_frame& k = b.frames[i];
    msghdr& msg = b.msgs[i].msg_hdr;
    const unsigned n = b.msgs[i].msg_len;
    time_ns = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMP) {
        timeval tv{};
        std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
        time_ns = static_cast<int64_t>(tv.tv_sec) * 1000000000 + static_cast<int64_t>(tv.tv_usec) * 1000;
      } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        counters_.rx_dropped += drops - last_drop_count_;  // the kernel's count is cumulative
        last_drop_count_ = drops;
      }
    }
    if (n != sizeof k) {
      ++counters_.not_classic;  // a CAN FD frame (larger struct)
      continue;
    }
    if ((k.can_id & CAN_ERR_FLAG) != 0) {
      count_error(k.can_id, k.data);
      continue;
    }
    if ((k.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0 || k.can_dlc > 8) {
      ++counters_.not_classic;
      continue;
    }
    out = can::CanFrame{};
    out.id = static_cast<uint16_t>(k.can_id & CAN_SFF_MASK);
    out.dlc = k.can_dlc;
    std::memcpy(out.data, k.data, k.can_dlc);
    ++counters_.received;
    return true;
  }
}

}  // namespace ugv::boards::host
