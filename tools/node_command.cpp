// ugv node compass|gps-lrf|master: one node in real time on a SocketCAN
// interface, as on its own computer of a bench or a vehicle: the same node
// code and slot table as on the microcontroller, its serial devices read
// without blocking the tick, its frames on the bus.
#include <signal.h>
#include <time.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "boards/host/host_board.hpp"
#include "boards/host/serial_port.hpp"
#include "boards/host/socketcan.hpp"
#include "boards/host/tx_rate_limit.hpp"
#include "hostsim/scenario/scenario.hpp"
#include "hostsim/sim/master_config.hpp"
#include "nodes/compass/compass_node.hpp"
#include "nodes/gps_lrf/gps_lrf_node.hpp"
#include "nodes/master/master_node.hpp"
#include "tools/bench/master_feed.hpp"
#include "tools/bench/node_log.hpp"
#include "tools/command.hpp"
#include "tools/scenario_path.hpp"

namespace {

namespace host = ugv::boards::host;
namespace bench = ugv::tools::bench;
namespace can = ugv::can;

constexpr const char* kUsage =
    "usage: ugv node compass|gps-lrf|master [--can IFACE] [options]\n"
    "\n"
    "Runs one node in real time on a SocketCAN interface, as on its own computer:\n"
    "its slot table at its 1 ms base tick, frames on the bus, serial devices read\n"
    "without blocking the tick. Stops on SIGINT or SIGTERM (or after --duration),\n"
    "then prints its slot statistics (MIN/MAX/AVG/OVR/SLP), its counters and the\n"
    "CAN interface's, and exits 0.\n"
    "\n"
    "  --can IFACE        the CAN interface (default can0; vcan0 for a virtual bus)\n"
    "  --compass DEV      compass: the compass's serial line (NMEA HDT/HDG)\n"
    "  --compass-baud N   its bit rate (default 9600)\n"
    "  --variation DEG    compass: magnetic variation for HDG sentences without one\n"
    "                     (east positive, default 0)\n"
    "  --gps DEV          gps-lrf: the GPS receiver's serial line (NMEA GGA/RMC)\n"
    "  --gps-baud N       its bit rate (default 115200)\n"
    "  --lrf DEV          gps-lrf: the Hokuyo URG-04LX's serial line; it starts at\n"
    "                     115200 baud and the node moves it to 750000 with SS\n"
    "  --scenario FILE    master: the mission and the site from a scenario file (a path,\n"
    "                     or a name in the scenarios folder), and the vehicle it names;\n"
    "                     default: the thesis's mission (Table 7.1), the NF origin at\n"
    "                     the first RTK fix\n"
    "  --vehicle FILE     master: the vehicle's parameters (calibration, laser mount,\n"
    "                     PTEM threshold and inflation, gains) from a vehicle file (a\n"
    "                     path, or a name in the vehicles folder); default: the\n"
    "                     scenario's vehicle, else thesis-tank\n"
    "  --log FILE         every frame sent and received, candump format (kernel\n"
    "                     receive stamps); its first line records the node's clock for\n"
    "                     `ugv replay`\n"
    "  --time-scale K     run K times faster than real time, with a plant and the other\n"
    "                     nodes told the same K (default 1: the vehicle's rate)\n"
    "  --duration S       stop after S seconds of node time\n"
    "  --first-tick N     the node's tick count at start (default 1)\n"
    "  --bitrate N        send no faster than a bus at N bit/s carries the frames (default\n"
    "                     500000, the vehicle's bus; a virtual bus has no rate of its\n"
    "                     own); 0: as fast as the interface takes them\n"
    "  --quiet            no status line every 10 s of node time\n"
    "\n"
    "compass needs --compass; gps-lrf needs --gps or --lrf (or both). A serial line that\n"
    "fails while running (an adapter unplugged) is reported and reopened every second;\n"
    "the node runs on without it. The master reads\n"
    "its encoders from plant_encoders frames and sends its duties as plant_pwm frames\n"
    "(docs/can.md); without encoder frames for 50 ms it holds the vehicle.\n"
    "Exit status: 0 stopped cleanly, 1 a device failed while running, 2 bad arguments\n"
    "or a device or interface that cannot be opened.\n";

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// The node's CAN port: the socket, held to the bus's bit rate, and the log of
// what it took.
struct LoggedCan {
  host::SocketCan* can = nullptr;
  bench::NodeLog* log = nullptr;
  host::TxRateLimit* limit = nullptr;
  static bool send(void* self, const can::CanFrame& f) {
    auto* p = static_cast<LoggedCan*>(self);
    if (p->limit != nullptr && !p->limit->take(f)) return false;
    if (!p->can->try_send(f)) {
      if (p->limit != nullptr) p->limit->give_back(f);
      return false;
    }
    if (p->log != nullptr) p->log->write(f, realtime_ns());
    return true;
  }
  can::CanPort port() { return can::CanPort{this, &LoggedCan::send}; }
};

// A serial line that may go away (a USB adapter unplugged, a plant that
// stopped): the node keeps running without it and reopens it every second.
struct Line {
  Line(const char* name, std::string path, uint32_t baud) : what(name), device(std::move(path)), open_baud(baud) {}
  const char* what;
  std::string device;
  uint32_t open_baud;
  std::unique_ptr<host::SerialPort> port;
  uint64_t bytes_in = 0, bytes_out = 0, losses = 0, retry_at = 0;
  std::string pending_out;
  uint64_t baud_refusals = 0;
  std::string last_error;

  void open() {
    if (!device.empty()) port = std::make_unique<host::SerialPort>(device, open_baud);
  }
  void lost(const std::exception& e, uint64_t k) {
    port.reset();
    ++losses;
    retry_at = k + 1000;
    pending_out.clear();
    std::fprintf(stderr, "ugv node: %s line lost: %s; reopening it every second\n", what, e.what());
  }
  void retry(uint64_t k) {
    if (port || device.empty() || k < retry_at) return;
    try {
      open();
      std::fprintf(stderr, "ugv node: %s line %s is back\n", what, device.c_str());
    } catch (const std::exception&) {
      retry_at = k + 1000;
    }
  }
  // Moves what has arrived into the node's ring, as far as the ring has room;
  // the rest stays in the kernel's buffer for the next tick.
  template <class Ring>
  void pump_in(Ring& ring, uint64_t k) {
    retry(k);
    if (!port) return;
    try {
      uint8_t buf[512];
      size_t room = Ring::kCapacity - ring.size();
      while (room > 0) {
        const size_t n = port->read_some(buf, room < sizeof buf ? room : sizeof buf);
        if (n == 0) break;
        for (size_t i = 0; i < n; ++i) ring.push(buf[i]);
        bytes_in += n;
        room -= n;
      }
    } catch (const std::exception& e) {
      lost(e, k);
    }
  }
  void pump_out(uint64_t k) {
    if (!port) {
      pending_out.clear();  // no line: the commands are lost, as on an unplugged cable
      return;
    }
    if (pending_out.empty()) return;
    try {
      const size_t n = port->write_some(reinterpret_cast<const uint8_t*>(pending_out.data()), pending_out.size());
      pending_out.erase(0, n);
      bytes_out += n;
    } catch (const std::exception& e) {
      lost(e, k);
    }
  }
  // The SCIP driver's rate changes (its BitrateSink).
  static void set_bitrate(void* self, uint32_t baud) {
    auto* l = static_cast<Line*>(self);
    if (!l->port) return;
    try {
      l->port->set_baud(baud);
    } catch (const std::exception& e) {
      // The driver hunts for the sensor's rate; a rate the adapter refuses is one it cannot use.
      ++l->baud_refusals;
      l->last_error = e.what();
    }
  }
};

bool parse_number(const std::string& v, double& out) {
  char* end = nullptr;
  out = std::strtod(v.c_str(), &end);
  return !v.empty() && *end == '\0' && std::isfinite(out);
}

bool parse_u32(const std::string& v, uint32_t& out) {
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || v[0] == '-' || n > 0xFFFFFFFFull) return false;
  out = static_cast<uint32_t>(n);
  return true;
}

void print_table(const char* node, const ugv::rt::SchedulerCore& sch) {
  static char buf[4096];
  ugv::rt::Text t(buf, sizeof buf);
  sch.format_stats(t);
  std::cout << node << " node slot statistics:\n" << t.c_str();
}

void print_can(const host::SocketCan& c) {
  const host::SocketCanCounters& k = c.counters();
  std::cout << "CAN " << c.interface() << ": sent " << k.sent << ", received " << k.received
            << ", transmit back-pressure " << k.tx_backpressure << ", dropped by the kernel " << k.rx_dropped
            << ", error frames " << k.error_frames << " (bus-off " << k.bus_off << ", controller "
            << k.controller_errors << ", no ack " << k.no_ack << ", bus errors " << k.bus_errors
            << "), not classic " << k.not_classic << '\n';
}

int run(const std::vector<std::string>& args) {
  if (args.empty()) return ugv::tools::usage_error("node", "which node: compass, gps-lrf or master");
  const std::string which = args[0];
  if (which != "compass" && which != "gps-lrf" && which != "master") {
    return ugv::tools::usage_error("node", "unknown node '" + which + "' (compass, gps-lrf or master)");
  }
  std::string iface = "can0", compass_dev, gps_dev, lrf_dev, scenario_arg, vehicle_arg, log_path;
  uint32_t compass_baud = 9600, gps_baud = 115200, first_tick = 1, bitrate = 500000;
  double variation_deg = 0, time_scale = 1;
  std::optional<double> duration_s;
  bool quiet = false;
  for (size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--quiet") {
      quiet = true;
      continue;
    }
    const bool takes_value = a == "--can" || a == "--compass" || a == "--compass-baud" || a == "--variation" ||
                             a == "--gps" || a == "--gps-baud" || a == "--lrf" || a == "--scenario" ||
                             a == "--vehicle" || a == "--log" || a == "--time-scale" || a == "--duration" || a == "--first-tick" ||
                             a == "--bitrate";
    if (!takes_value) return ugv::tools::usage_error("node", "unknown option " + a);
    if (i + 1 >= args.size()) return ugv::tools::usage_error("node", a + " needs a value");
    const std::string& v = args[++i];
    double x = 0;
    if (a == "--can") {
      iface = v;
    } else if (a == "--compass") {
      compass_dev = v;
    } else if (a == "--gps") {
      gps_dev = v;
    } else if (a == "--lrf") {
      lrf_dev = v;
    } else if (a == "--scenario") {
      scenario_arg = v;
    } else if (a == "--vehicle") {
      vehicle_arg = v;
    } else if (a == "--log") {
      log_path = v;
    } else if (a == "--compass-baud" || a == "--gps-baud") {
      uint32_t b = 0;
      if (!parse_u32(v, b) || b == 0) return ugv::tools::usage_error("node", "bad bit rate for " + a + ": " + v);
      (a == "--gps-baud" ? gps_baud : compass_baud) = b;
    } else if (a == "--first-tick") {
      if (!parse_u32(v, first_tick)) return ugv::tools::usage_error("node", "bad tick: " + v);
    } else if (a == "--bitrate") {
      if (!parse_u32(v, bitrate)) return ugv::tools::usage_error("node", "bad bit rate: " + v);
    } else if (!parse_number(v, x)) {
      return ugv::tools::usage_error("node", "bad number for " + a + ": " + v);
    } else if (a == "--variation") {
      if (std::abs(x) > 180) return ugv::tools::usage_error("node", "variation beyond ±180°: " + v);
      variation_deg = x;
    } else if (a == "--time-scale") {
      if (!(x > 0) || x > 1000) return ugv::tools::usage_error("node", "time scale must be in (0, 1000]: " + v);
      time_scale = x;
    } else {
      if (!(x > 0)) return ugv::tools::usage_error("node", "duration must be > 0: " + v);
      duration_s = x;
    }
  }
  // Options of another node are a mistake worth naming.
  if (which != "compass" && !compass_dev.empty()) return ugv::tools::usage_error("node", "--compass is for the compass node");
  if (which != "gps-lrf" && (!gps_dev.empty() || !lrf_dev.empty())) {
    return ugv::tools::usage_error("node", "--gps and --lrf are for the gps-lrf node");
  }
  if (which != "master" && !scenario_arg.empty()) return ugv::tools::usage_error("node", "--scenario is for the master node");
  if (which != "master" && !vehicle_arg.empty()) return ugv::tools::usage_error("node", "--vehicle is for the master node");
  if (which == "compass" && compass_dev.empty()) return ugv::tools::usage_error("node", "compass needs --compass DEV");
  if (which == "gps-lrf" && gps_dev.empty() && lrf_dev.empty()) {
    return ugv::tools::usage_error("node", "gps-lrf needs --gps DEV, --lrf DEV or both");
  }

  ugv::hostsim::sim::MasterSetup master;
  if (which == "master") {
    try {
      master = ugv::hostsim::sim::master_setup(scenario_arg, vehicle_arg, ugv::tools::scenarios_dir());
    } catch (const std::exception& e) {
      std::cerr << "ugv node: " << e.what() << '\n';
      return 2;
    }
  }

  const can::Node node_id =
      which == "compass" ? can::Node::compass : (which == "gps-lrf" ? can::Node::gps_lrf : can::Node::master);
  const char* node_name = can::kNodeNames[static_cast<uint8_t>(node_id)];
  std::unique_ptr<host::SocketCan> socket;
  Line compass_line{"compass", compass_dev, compass_baud};
  Line gps_line{"GPS", gps_dev, gps_baud};
  Line lrf_line{"LRF", lrf_dev, 115200};  // the URG-04LX's rate at power-on
  try {
    socket = std::make_unique<host::SocketCan>(iface, host::message_map_filters(node_id));
    compass_line.open();
    gps_line.open();
    lrf_line.open();
  } catch (const std::exception& e) {
    std::cerr << "ugv node: " << e.what() << '\n';
    return 2;
  }

  struct sigaction sa {};
  sa.sa_handler = &on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  host::install_clock();

  host::Pacer pacer(1e6 / time_scale);
  pacer.start();
  bench::NodeLogHeader header;
  header.node = node_name;
  header.interface = iface;
  header.clock.first_tick = first_tick;
  header.clock.epoch_us = pacer.start_realtime_ns() / 1000;
  header.clock.time_scale = time_scale;
  header.clock.tick_us = 1000;
  header.scenario = master.scenario_file;
  header.vehicle = master.vehicle_file;
  const host::NodeClock& clock = header.clock;

  std::unique_ptr<bench::NodeLog> log;
  if (!log_path.empty()) {
    try {
      log = std::make_unique<bench::NodeLog>(log_path, header);
    } catch (const std::exception& e) {
      std::cerr << "ugv node: " << e.what() << '\n';
      return 2;
    }
  }
  host::TxRateLimit limit(bitrate, 1000);
  LoggedCan out{socket.get(), log.get(), &limit};
  std::unique_ptr<bench::MasterFeed> feed;

  if (which == "compass") {
    ugv::nodes::compass::Config c;
    c.variation_deg = variation_deg;
    ugv::nodes::compass::start(first_tick, out.port(), c);
  } else if (which == "gps-lrf") {
    ugv::nodes::gps_lrf::Config c;
    if (!lrf_dev.empty()) c.lrf_bitrate = ugv::scip::BitrateSink{&lrf_line, &Line::set_bitrate};
    ugv::nodes::gps_lrf::start(first_tick, out.port(), c);
  } else {
    feed = std::make_unique<bench::MasterFeed>(clock, out.port());
    feed->start(out.port(), master.config);
  }
  const std::string what =
      which != "master" ? ""
                        : ", vehicle " + master.vehicle_name + ", " +
                              (master.scenario_file.empty() ? "default mission" : master.scenario_file);
  std::fprintf(stderr, "ugv node: %s on %s%s, %g× real time%s\n", node_name, iface.c_str(), what.c_str(), time_scale,
               log ? (", logging to " + log_path).c_str() : "");

  const uint64_t last_k = duration_s ? static_cast<uint64_t>(std::llround(*duration_s * 1000.0)) : UINT64_MAX;
  int status = 0;
  uint64_t k = 0;
  char line[1024];
  try {
    for (; k < last_k && !g_stop.load(); ++k) {
      const uint32_t behind = pacer.wait_for(k);
      const uint32_t tick = first_tick + static_cast<uint32_t>(k);
      can::CanFrame f;
      int64_t stamp_ns = 0;
      while (socket->receive(f, stamp_ns)) {
        const bool late = feed && feed->receive(f, stamp_ns / 1000, tick);
        if (log && late) log->note_read_tick(tick);
        if (log) log->write(f, stamp_ns);
      }
      limit.tick();
      if (which == "compass") {
        compass_line.pump_in(ugv::nodes::compass::uart_rx(), k);
        ugv::nodes::compass::run_tick(tick, tick + behind);
      } else if (which == "gps-lrf") {
        gps_line.pump_in(ugv::nodes::gps_lrf::gps_rx(), k);
        lrf_line.pump_in(ugv::nodes::gps_lrf::lrf_rx(), k);
        ugv::nodes::gps_lrf::run_tick(tick, tick + behind);
        uint8_t b;
        while (ugv::nodes::gps_lrf::lrf_tx().pop(b)) lrf_line.pending_out.push_back(static_cast<char>(b));
        lrf_line.pump_out(k);
      } else {
        feed->run_tick(tick, tick + behind);
      }
      if (!quiet && k % 10000 == 9999) {
        ugv::rt::Text t(line, sizeof line);
        if (which == "compass") ugv::nodes::compass::format_status(t);
        if (which == "gps-lrf") ugv::nodes::gps_lrf::format_status(t);
        if (which == "master") ugv::nodes::master::format_status(t);
        std::fprintf(stderr, "ugv node: %.0f s: %s", static_cast<double>(k + 1) * 1e-3, t.c_str());
      }
    }
    if (log) log->flush();
  } catch (const std::exception& e) {
    std::cerr << "ugv node: " << e.what() << '\n';
    status = 1;
  }

  std::cout << node_name << " node stopped after " << k << " ticks (" << static_cast<double>(k) * 1e-3
            << " s of node time); late ticks " << pacer.late_ticks() << ", most late " << pacer.max_lateness_us()
            << " us\n";
  const ugv::rt::SchedulerCore& sch = which == "compass"   ? ugv::nodes::compass::scheduler()
                                      : which == "gps-lrf" ? ugv::nodes::gps_lrf::scheduler()
                                                           : ugv::nodes::master::scheduler();
  print_table(node_name, sch);
  ugv::rt::Text t(line, sizeof line);
  if (which == "compass") ugv::nodes::compass::format_status(t);
  if (which == "gps-lrf") ugv::nodes::gps_lrf::format_status(t);
  if (which == "master") ugv::nodes::master::format_status(t);
  std::cout << t.c_str();
  print_can(*socket);
  for (const Line* l : {&compass_line, &gps_line, &lrf_line}) {
    if (l->device.empty()) continue;
    std::cout << l->what << " line " << l->device << ": " << l->bytes_in << " bytes in";
    if (l->bytes_out != 0) std::cout << ", " << l->bytes_out << " out";
    if (l->port) std::cout << ", now at " << l->port->baud() << " baud";
    if (l->losses != 0) std::cout << "; lost " << l->losses << " times" << (l->port ? "" : ", not back");
    if (l->baud_refusals != 0) std::cout << "; " << l->baud_refusals << " rates refused (" << l->last_error << ")";
    std::cout << '\n';
  }
  if (bitrate != 0) std::cout << "frames held back to " << bitrate << " bit/s: " << limit.refused() << " times\n";
  if (feed) {
    const host::PlantLinkCounters& p = feed->link().counters();
    std::cout << "drive frames: encoders " << p.encoder_frames << " (lost " << p.encoder_lost << ", repeated "
              << p.encoder_repeats << ", malformed " << p.encoder_malformed << "), stale reads " << p.stale_reads
              << "; duties sent " << p.pwm_sent << " (back-pressure " << p.pwm_backpressure << ", superseded "
              << p.pwm_superseded << "); ticks with frames waiting for the receive ring " << feed->ticks_held()
              << '\n';
  }
  if (log) std::cout << "log " << log_path << ": " << log->lines() << " frames\n";
  return status;
}

}  // namespace

UGV_COMMAND(node, "node", "run one node in real time on a SocketCAN interface (bench or vehicle)", kUsage, &run);
