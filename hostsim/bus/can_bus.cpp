#include "hostsim/bus/can_bus.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "hostsim/bus/frame_bits.hpp"
#include "machines/can/message_map.hpp"

namespace ugv::hostsim::bus {

// A node's transmit FIFO: as many slots as it has mailboxes, used as a ring.
class CanBus::Mailboxes {
 public:
  explicit Mailboxes(size_t capacity) : slots_(capacity) {}
  bool empty() const { return count_ == 0; }
  size_t size() const { return count_; }
  const Loaded& front() const { return slots_[head_]; }
  void push_back(const Loaded& l) {  // size() < capacity
    size_t at = head_ + count_;
    if (at >= slots_.size()) at -= slots_.size();
    slots_[at] = l;
    ++count_;
  }
  void pop_front() {  // !empty()
    if (++head_ == slots_.size()) head_ = 0;
    --count_;
  }

 private:
  std::vector<Loaded> slots_;
  size_t head_ = 0;
  size_t count_ = 0;
};

struct CanBus::Node {
  CanBus* bus;
  int index;
  std::string name;
  Receiver rx;
  size_t mailboxes;
  Mailboxes fifo;  // front: the head, or the frame on the wire
  NodeStats stats;
};

namespace {

// Clears the flag on every way out, so an exception from a callback leaves the
// bus usable.
class CallbackScope {
 public:
  explicit CallbackScope(bool& flag) : flag_(flag) { flag_ = true; }
  ~CallbackScope() { flag_ = false; }
  CallbackScope(const CallbackScope&) = delete;
  CallbackScope& operator=(const CallbackScope&) = delete;

 private:
  bool& flag_;
};

}  // namespace

CanBus::CanBus(BusParams params)
    : params_(std::move(params)),
      now_ns_(params_.start_ns),
      idle_since_ns_(params_.start_ns),
      window_busy_ns_(1, 0),
      window_start_ns_(params_.start_ns) {
  if (params_.bitrate == 0) throw std::invalid_argument("CanBus: bit rate must be positive");
  if (params_.load_window_ns <= 0) throw std::invalid_argument("CanBus: load window must be positive");
  for (size_t bits = 0; bits < frame_ns_.size(); ++bits) frame_ns_[bits] = duration_ns(static_cast<uint32_t>(bits));
}

CanBus::~CanBus() = default;

int CanBus::attach(std::string name, Receiver rx, size_t mailboxes) {
  if (in_callback_) throw std::logic_error("CanBus: attach() from inside a bus callback");
  if (mailboxes == 0) throw std::invalid_argument("CanBus: node '" + name + "' needs at least one mailbox");
  auto node = std::make_unique<Node>(Node{this, 0, {}, {}, mailboxes, Mailboxes(mailboxes), {}});
  node->bus = this;
  node->index = static_cast<int>(nodes_.size());
  node->stats.name = name;
  node->stats.mailboxes = mailboxes;
  node->name = std::move(name);
  node->rx = std::move(rx);
  node->mailboxes = mailboxes;
  nodes_.push_back(std::move(node));
  return nodes_.back()->index;
}

const CanBus::Node& CanBus::node_at(int node) const {
  if (node < 0 || static_cast<size_t>(node) >= nodes_.size()) {
    throw std::out_of_range("CanBus: no node " + std::to_string(node));
  }
  return *nodes_[static_cast<size_t>(node)];
}

CanBus::Node& CanBus::node_at(int node) { return const_cast<Node&>(std::as_const(*this).node_at(node)); }

can::CanPort CanBus::port(int node) { return can::CanPort{&node_at(node), &CanBus::port_try_send}; }

bool CanBus::port_try_send(void* context, const can::CanFrame& frame) {
  Node* n = static_cast<Node*>(context);
  return n->bus->try_send(n->index, frame);
}

bool CanBus::try_send(int node, const can::CanFrame& frame) {
  if (node < 0 || static_cast<size_t>(node) >= nodes_.size()) return false;
  Node& n = *nodes_[static_cast<size_t>(node)];
  if (!can::valid(frame)) {
    ++n.stats.refused_invalid;
    return false;
  }
  if (n.fifo.size() >= n.mailboxes) {
    ++n.stats.refused_full;
    return false;
  }
  Loaded l{frame, now_ns_};
  // Bytes past dlc are never sent; clearing them keeps equal frames equal in logs.
  for (uint8_t i = frame.dlc; i < can::kMaxDlc; ++i) l.frame.data[i] = 0;
  n.fifo.push_back(l);
  ++queued_;
  return true;
}

int64_t CanBus::duration_ns(uint32_t bits) const {
  const uint64_t num = static_cast<uint64_t>(bits) * 1'000'000'000ull;
  return static_cast<int64_t>((num + params_.bitrate - 1) / params_.bitrate);
}

size_t CanBus::pending(int node) const { return node_at(node).fifo.size(); }

size_t CanBus::free_mailboxes(int node) const {
  const Node& n = node_at(node);
  return n.mailboxes - n.fifo.size();
}

void CanBus::add_busy(int64_t start_ns, int64_t end_ns) {
  busy_committed_ns_ += end_ns - start_ns;
  const int64_t w = params_.load_window_ns;
  int64_t t = start_ns;
  while (t < end_ns) {
    // Mostly the window of the frame before.
    if (t < window_start_ns_ || t - window_start_ns_ >= w) {
      window_ = static_cast<size_t>((t - params_.start_ns) / w);
      window_start_ns_ = params_.start_ns + static_cast<int64_t>(window_) * w;
      if (window_busy_ns_.size() <= window_) window_busy_ns_.resize(window_ + 1, 0);
    }
    const int64_t upto = std::min(end_ns, window_start_ns_ + w);
    window_busy_ns_[window_] += upto - t;
    t = upto;
  }
}

bool CanBus::start_next(int64_t limit_ns) {
  if (queued_ == 0) return false;
  // One pass: the lowest id among the heads already waiting when the bus went
  // idle (arbitration then, at idle_since_ns_), else among the heads loaded
  // first after that (arbitration at their loading). Strict < keeps the lower
  // node index on equal ids.
  Node* waiting = nullptr;
  Node* first = nullptr;
  int64_t first_ns = 0;
  for (const auto& n : nodes_) {
    if (n->fifo.empty()) continue;
    const Loaded& head = n->fifo.front();
    if (head.loaded_ns <= idle_since_ns_) {
      if (waiting == nullptr || head.frame.id < waiting->fifo.front().frame.id) waiting = n.get();
    } else if (first == nullptr || head.loaded_ns < first_ns ||
               (head.loaded_ns == first_ns && head.frame.id < first->fifo.front().frame.id)) {
      first = n.get();
      first_ns = head.loaded_ns;
    }
  }
  Node* const winner = waiting != nullptr ? waiting : first;
  const int64_t arbitration_ns = waiting != nullptr ? idle_since_ns_ : first_ns;
  if (arbitration_ns >= limit_ns) return false;

  const can::CanFrame& f = winner->fifo.front().frame;
  const uint16_t bits = bus_bits_(f);
  const int64_t end_ns = arbitration_ns + (bits < frame_ns_.size() ? frame_ns_[bits] : duration_ns(bits));
  on_wire_ = OnWire{winner->index, arbitration_ns, end_ns, bits};
  if (arbitration_ns >= window_start_ns_ && end_ns - window_start_ns_ <= params_.load_window_ns) {
    busy_committed_ns_ += end_ns - arbitration_ns;  // add_busy's common case: within the last frame's window
    window_busy_ns_[window_] += end_ns - arbitration_ns;
  } else {
    add_busy(arbitration_ns, end_ns);
  }
  return true;
}

void CanBus::finish_on_wire() {
  const OnWire w = *on_wire_;
  Node& sender = *nodes_[static_cast<size_t>(w.node)];
  const Loaded sent = sender.fifo.front();
  // The mailbox frees at the end of the frame, before anyone reacts to it.
  sender.fifo.pop_front();
  --queued_;
  on_wire_.reset();
  idle_since_ns_ = w.end_ns;
  now_ns_ = w.end_ns;

  const uint16_t bits = w.bits;
  const int64_t latency_ns = w.end_ns - sent.loaded_ns;
  ++frames_;
  ++sender.stats.frames_sent;
  sender.stats.bits_sent += bits;
  IdStats*& slot = id_slot_[sent.frame.id & can::kMaxStandardId];
  if (slot == nullptr) slot = &id_stats_[sent.frame.id];
  IdStats& s = *slot;
  if (s.frames == 0) {
    s.id = sent.frame.id;
    s.sender = w.node;
    s.latency_min_ns = latency_ns;
    s.latency_max_ns = latency_ns;
  } else {
    if (s.sender != w.node) s.several_senders = true;
    s.latency_min_ns = std::min(s.latency_min_ns, latency_ns);
    s.latency_max_ns = std::max(s.latency_max_ns, latency_ns);
  }
  ++s.frames;
  s.bits += bits;
  s.busy_ns += w.end_ns - w.start_ns;
  s.latency_total_ns += latency_ns;

  const CallbackScope scope(in_callback_);
  if (observer_) observer_(Delivered{sent.frame, w.node, w.start_ns, w.end_ns, sent.loaded_ns});
  // Index order, and nodes_ cannot change here (attach is refused in callbacks).
  for (const auto& n : nodes_) {
    if (n->index == w.node) continue;
    ++n->stats.frames_received;
    if (n->rx) n->rx(sent.frame, w.end_ns);
  }
}

void CanBus::advance_to(int64_t t_ns) {
  if (in_callback_) throw std::logic_error("CanBus: advance_to() from inside a bus callback");
  if (t_ns < now_ns_) {
    throw std::invalid_argument("CanBus: time went backwards (" + std::to_string(t_ns) + " ns after " +
                                std::to_string(now_ns_) + " ns)");
  }
  // Each pass ends one frame or starts one; both are bounded by the frames loaded.
  for (;;) {
    if (on_wire_) {
      if (on_wire_->end_ns > t_ns) break;
      finish_on_wire();
    } else if (!start_next(t_ns)) {
      break;
    }
  }
  now_ns_ = t_ns;
}

int64_t CanBus::busy_ns() const {
  int64_t busy = busy_committed_ns_;
  if (on_wire_ && on_wire_->end_ns > now_ns_) busy -= on_wire_->end_ns - std::max(now_ns_, on_wire_->start_ns);
  return busy;
}

double CanBus::load() const {
  const int64_t elapsed = elapsed_ns();
  return elapsed <= 0 ? 0.0 : static_cast<double>(busy_ns()) / static_cast<double>(elapsed);
}

std::vector<double> CanBus::window_loads() const {
  const auto complete = static_cast<size_t>(elapsed_ns() / params_.load_window_ns);
  std::vector<double> loads(complete, 0.0);
  // A complete window ends at or before now, so everything committed to it has elapsed.
  for (size_t k = 0; k < complete && k < window_busy_ns_.size(); ++k) {
    loads[k] = static_cast<double>(window_busy_ns_[k]) / static_cast<double>(params_.load_window_ns);
  }
  return loads;
}

double CanBus::peak_window_load() const {
  const std::vector<double> loads = window_loads();
  return loads.empty() ? 0.0 : *std::max_element(loads.begin(), loads.end());
}

int64_t CanBus::peak_window_start_ns() const {
  const std::vector<double> loads = window_loads();
  if (loads.empty()) return params_.start_ns;
  const auto k = static_cast<int64_t>(std::max_element(loads.begin(), loads.end()) - loads.begin());
  return params_.start_ns + k * params_.load_window_ns;
}

NodeStats CanBus::node_stats(int node) const { return node_at(node).stats; }

namespace {

template <typename... Args>
void append(std::string& out, const char* format, Args... args) {
  const int n = std::snprintf(nullptr, 0, format, args...);
  if (n <= 0) return;
  const size_t at = out.size();
  out.resize(at + static_cast<size_t>(n) + 1);
  std::snprintf(out.data() + at, static_cast<size_t>(n) + 1, format, args...);
  out.resize(at + static_cast<size_t>(n));
}

double us(int64_t ns) { return static_cast<double>(ns) / 1000.0; }
double us(double ns) { return ns / 1000.0; }

}  // namespace

std::string CanBus::format_stats() const {
  std::string out;
  append(out, "CAN %s  %.1f kbit/s  elapsed %.6f s  frames %llu  load %.2f %%", params_.channel.c_str(),
         params_.bitrate / 1000.0, static_cast<double>(elapsed_ns()) * 1e-9,
         static_cast<unsigned long long>(frames_), 100.0 * load());
  if (window_loads().empty()) {
    append(out, "  peak -- (no %.0f ms window elapsed)\n", static_cast<double>(params_.load_window_ns) * 1e-6);
  } else {
    append(out, "  peak %.2f %% (%.0f ms window from %.3f s)\n", 100.0 * peak_window_load(),
           static_cast<double>(params_.load_window_ns) * 1e-6,
           static_cast<double>(peak_window_start_ns() - params_.start_ns) * 1e-9);
  }
  append(out, "%-6s %-20s %-10s %9s %11s %9s %8s %12s %12s %12s\n", "id", "message", "sender", "frames", "bits",
         "bits/fr", "load %", "lat min us", "lat mean us", "lat max us");
  const double elapsed = static_cast<double>(elapsed_ns());
  for (const auto& [id, s] : id_stats_) {
    const can::Message* m = can::find_message(id);
    std::string sender = nodes_[static_cast<size_t>(s.sender)]->name;
    if (s.several_senders) sender += "+";
    append(out, "0x%03X  %-20s %-10s %9llu %11llu %9.1f %8.2f %12.1f %12.1f %12.1f\n", id,
           m != nullptr ? m->name : "-", sender.c_str(), static_cast<unsigned long long>(s.frames),
           static_cast<unsigned long long>(s.bits), static_cast<double>(s.bits) / static_cast<double>(s.frames),
           elapsed > 0 ? 100.0 * static_cast<double>(s.busy_ns) / elapsed : 0.0, us(s.latency_min_ns), us(s.latency_mean_ns()),
           us(s.latency_max_ns));
  }
  append(out, "%-12s %9s %9s %11s %9s %12s %15s\n", "node", "mailboxes", "sent", "bits sent", "received",
         "refused full", "refused invalid");
  for (const auto& n : nodes_) {
    const NodeStats& s = n->stats;
    append(out, "%-12s %9zu %9llu %11llu %9llu %12llu %15llu\n", s.name.c_str(), s.mailboxes,
           static_cast<unsigned long long>(s.frames_sent), static_cast<unsigned long long>(s.bits_sent),
           static_cast<unsigned long long>(s.frames_received), static_cast<unsigned long long>(s.refused_full),
           static_cast<unsigned long long>(s.refused_invalid));
  }
  if (std::any_of(id_stats_.begin(), id_stats_.end(), [](const auto& e) { return e.second.several_senders; })) {
    out += "+: more than one node sent this id (each id must have one sender)\n";
  }
  return out;
}

}  // namespace ugv::hostsim::bus
