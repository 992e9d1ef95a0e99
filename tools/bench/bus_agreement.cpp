#include "tools/bench/bus_agreement.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <cstring>
#include <stdexcept>

#include "hostsim/bus/candump.hpp"
#include "machines/can/message_map.hpp"
#include "tools/bench/node_log.hpp"

namespace ugv::tools::bench {
namespace {

// Frames sent while one log had only just started or was about to stop may
// have reached it or not: the coverage check leaves this much out at each end.
constexpr int64_t kEdgeNs = 200'000'000;

int node_index(const std::string& name) {
  for (uint8_t n = 0; n < can::kNodeCount; ++n) {
    if (name == can::kNodeNames[n]) return n;
  }
  return -1;
}

int sender_of(uint16_t id) {
  const can::Message* m = can::find_message(id);
  return m == nullptr ? -1 : static_cast<int>(m->sender);
}

bool accepts(int receiver, uint16_t id) {
  if (receiver == static_cast<int>(can::Node::plant)) return true;  // the bench's bus monitor
  const can::Message* m = can::find_message(id);
  return m != nullptr && (m->receivers & (1u << receiver)) != 0;
}

bool same(const can::CanFrame& a, const can::CanFrame& b) {
  return a.id == b.id && a.dlc == b.dlc && std::memcmp(a.data, b.data, a.dlc) == 0;
}

std::string describe(const can::CanFrame& f) {
  char buf[64];
  int n = std::snprintf(buf, sizeof buf, "%03X#", f.id);
  for (uint8_t i = 0; i < f.dlc && n < 60; ++i) n += std::snprintf(buf + n, sizeof buf - n, "%02X", f.data[i]);
  return buf;
}

}  // namespace

Recording read_recording(const std::string& path) {
  const std::optional<NodeLogHeader> h = read_header(path);
  if (!h) throw std::runtime_error(path + ": not a node log (no '# ugv node' header line)");
  if (node_index(h->node) < 0) throw std::runtime_error(path + ": unknown node '" + h->node + "' in its header");
  Recording r;
  r.path = path;
  r.node = h->node;
  for (const hostsim::bus::CandumpRecord& rec : hostsim::bus::read_candump_file(path)) {
    r.t_ns.push_back(rec.t_ns);
    r.frames.push_back(rec.frame);
  }
  return r;
}

std::vector<PairAgreement> check_agreement(const std::vector<Recording>& logs) {
  std::vector<PairAgreement> out;
  for (const Recording& a : logs) {
    const int sender = node_index(a.node);
    for (const Recording& b : logs) {
      if (&a == &b) continue;
      const int receiver = node_index(b.node);
      std::vector<size_t> sent;  // indices into a
      for (size_t i = 0; i < a.frames.size(); ++i) {
        if (sender_of(a.frames[i].id) == sender && accepts(receiver, a.frames[i].id)) sent.push_back(i);
      }
      std::vector<size_t> got;  // indices into b
      for (size_t i = 0; i < b.frames.size(); ++i) {
        if (sender_of(b.frames[i].id) == sender) got.push_back(i);
      }
      if (sent.empty() && got.empty()) continue;
      PairAgreement p;
      p.sender = a.node;
      p.receiver = b.node;
      p.sent = sent.size();
      p.received = got.size();
      // The span both were recording.
      const int64_t from = std::max(a.t_ns.empty() ? 0 : a.t_ns.front(), b.t_ns.empty() ? 0 : b.t_ns.front()) + kEdgeNs;
      const int64_t to = std::min(a.t_ns.empty() ? 0 : a.t_ns.back(), b.t_ns.empty() ? 0 : b.t_ns.back()) - kEdgeNs;
      size_t first_needed = sent.size(), last_needed = 0;
      for (size_t k = 0; k < sent.size(); ++k) {
        const int64_t t = a.t_ns[sent[k]];
        if (t < from || t > to) continue;
        ++p.overlap;
        if (first_needed == sent.size()) first_needed = k;
        last_needed = k;
      }
      if (got.empty()) {
        p.problem = p.overlap == 0 ? "" : b.node + " has none of the " + std::to_string(p.overlap) + " frames " +
                                              a.node + " sent while both were recording";
        p.agree = p.overlap == 0;
        out.push_back(p);
        continue;
      }
      // Where b's run of a's frames starts in a's; the longest prefix found tells
      // the first difference when none matches whole.
      size_t best_len = 0, best_at = 0;
      bool found = false;
      size_t at = 0;
      for (size_t s = 0; s + got.size() <= sent.size() && !found; ++s) {
        if (!same(a.frames[sent[s]], b.frames[got[0]])) continue;
        size_t n = 0;
        while (n < got.size() && same(a.frames[sent[s + n]], b.frames[got[n]])) ++n;
        if (n == got.size()) {
          found = true;
          at = s;
        } else if (n > best_len) {
          best_len = n;
          best_at = s;
        }
      }
      if (!found) {
        if (best_len == 0) {
          p.problem = "the first frame of " + a.node + " in " + b.node + "'s log (" + describe(b.frames[got[0]]) +
                      ") is not one " + a.node + " sent";
        } else {
          const size_t n = best_len;
          p.problem = "after " + std::to_string(n) + " equal frames, " + b.node + " has " +
                      describe(b.frames[got[n]]) + " where " + a.node + " sent " +
                      (best_at + n < sent.size() ? describe(a.frames[sent[best_at + n]]) : std::string("nothing more"));
        }
      } else if (p.overlap > 0 && (first_needed < at || last_needed >= at + got.size())) {
        p.problem = b.node + " misses frames " + a.node + " sent while both were recording (" +
                    std::to_string(first_needed < at ? at - first_needed : last_needed + 1 - (at + got.size())) +
                    (first_needed < at ? " at the start)" : " at the end)");
      } else {
        p.agree = true;
      }
      out.push_back(p);
    }
  }
  return out;
}

}  // namespace ugv::tools::bench
