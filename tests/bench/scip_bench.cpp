// Decode cost of one full URG-04LX scan (MD, steps 44..725, 3-character
// ranges: 2 137 bytes) through ScipParser, byte by byte as a node feeds it.
//
// Instructions per scan (x86), counting only the function below:
//   valgrind --tool=callgrind --toggle-collect=scip_bench_decode_one_scan
//            ugv_bench --benchmark_filter=ScipDecode --benchmark_min_time=0.01
//   callgrind_annotate callgrind.out.<pid> | head   (total Ir / number of calls)
// and the same with scip_bench_drain_one_scan for the paths through a ring
// (byte by byte with set_inbox(), a line at a time with set_ring()).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>

#include "machines/scip/scip_parser.hpp"
#include "runtime/ring.hpp"

namespace {

char sum_of(const std::string& s) {
  unsigned total = 0;
  for (unsigned char c : s) total += c;
  return static_cast<char>('0' + total % 64);
}

std::string encode(uint32_t value, int width) {
  std::string s(static_cast<size_t>(width), '0');
  for (int i = width - 1; i >= 0; --i) {
    s[static_cast<size_t>(i)] = static_cast<char>('0' + value % 64);
    value /= 64;
  }
  return s;
}

// An MD data reply for 682 steps, ranges 20..4019 mm with a few error codes.
std::string full_md_reply() {
  std::string data;
  for (uint32_t i = 0; i < 682; ++i) data += encode(i % 50 == 7 ? 7 : 20 + (i * 7919) % 4000, 3);
  std::string reply = "MD0044072501000\n99b\n";
  const std::string ts = encode(123456, 4);
  reply += ts + sum_of(ts) + "\n";
  for (size_t at = 0; at < data.size(); at += 64) {
    const std::string block = data.substr(at, 64);
    reply += block + sum_of(block) + "\n";
  }
  return reply + "\n";
}

}  // namespace

extern "C" __attribute__((noinline)) uint32_t scip_bench_decode_one_scan(ugv::scip::ScipParser& parser,
                                                                         const uint8_t* bytes, size_t n) {
  parser.feed(bytes, n);
  return parser.counters().scans;
}

// As a node runs it: the bytes wait in the UART ring, one release drains them.
extern "C" __attribute__((noinline)) uint32_t scip_bench_drain_one_scan(ugv::scip::ScipParser& parser,
                                                                        uint32_t tick) {
  parser.release(ugv::rt::Release{tick, 1, 0});
  return parser.counters().scans;
}

namespace {

void BM_ScipDecodeMd682(benchmark::State& state) {
  const std::string reply = full_md_reply();
  const auto* bytes = reinterpret_cast<const uint8_t*>(reply.data());
  static ugv::scip::ScipParser parser;
  uint32_t sum_mm = 0;
  ugv::scip::Listener l;
  l.context = &sum_mm;
  // Stands for the consumer that packs the scan: touches every range once.
  l.scan = [](void* c, const ugv::scip::Scan& s) {
    uint32_t total = 0;
    for (uint16_t i = 0; i < s.count; ++i) total += s.range_mm[i];
    *static_cast<uint32_t*>(c) += total;
  };
  parser.connect(l);
  const uint32_t before = parser.counters().scans;
  for (auto _ : state) {
    benchmark::DoNotOptimize(scip_bench_decode_one_scan(parser, bytes, reply.size()));
  }
  const uint32_t scans = parser.counters().scans - before;
  if (scans != state.iterations() || parser.counters().errors() != 0) state.SkipWithError("scan not decoded");
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * reply.size()));
  state.counters["bytes_per_scan"] = static_cast<double>(reply.size());
  benchmark::DoNotOptimize(sum_mm);
}
BENCHMARK(BM_ScipDecodeMd682);

void BM_ScipDecodeMd682FromRing(benchmark::State& state) {
  const std::string reply = full_md_reply();
  static ugv::rt::Ring<uint8_t, 4096> ring;
  static ugv::scip::ScipParser parser;
  parser.set_inbox(&ring, 4096);
  const uint32_t before = parser.counters().scans;
  uint32_t tick = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (char c : reply) ring.push(static_cast<uint8_t>(c));
    state.ResumeTiming();
    benchmark::DoNotOptimize(scip_bench_drain_one_scan(parser, ++tick));
  }
  const uint32_t scans = parser.counters().scans - before;
  if (scans != state.iterations() || parser.counters().errors() != 0) state.SkipWithError("scan not decoded");
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * reply.size()));
}
BENCHMARK(BM_ScipDecodeMd682FromRing);

// The gps_lrf node's path: set_ring(), a line's bytes copied, not evaluated.
void BM_ScipDecodeMd682FromRingLineAtATime(benchmark::State& state) {
  const std::string reply = full_md_reply();
  static ugv::rt::Ring<uint8_t, 4096> ring;
  static ugv::scip::ScipParser parser;
  parser.set_ring(&ring, 4096);
  const uint32_t before = parser.counters().scans;
  uint32_t tick = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (char c : reply) ring.push(static_cast<uint8_t>(c));
    state.ResumeTiming();
    benchmark::DoNotOptimize(scip_bench_drain_one_scan(parser, ++tick));
  }
  const uint32_t scans = parser.counters().scans - before;
  if (scans != state.iterations() || parser.counters().errors() != 0) state.SkipWithError("scan not decoded");
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * reply.size()));
}
BENCHMARK(BM_ScipDecodeMd682FromRingLineAtATime);

}  // namespace
