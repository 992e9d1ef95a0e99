#pragma once
// A heading sensor (the thesis's GS Revolution) streaming NMEA 0183.
//
// At each epoch k (k / rate_hz) it samples the vehicle's true heading and adds
//   bias   current_bias_deg_per_a × both motors' current (the motors' field;
//          thesis §7.2.1: readings wandered while the tank drove)
//   wander a slow Gauss–Markov disturbance (wander_sigma_deg, wander_tau_s)
//   noise  white, noise_sigma_deg
// and sends, latency_s later,
//   HDT  $HCHDT,<true heading>,T*hh  — the compass applies the site's
//        declination itself
//   HDG  $HCHDG,<magnetic sensor heading>,<deviation>,E|W,<variation>,E|W*hh
//        with true = magnetic + deviation + variation (east positive), the
//        variation being the site's declination.
//
// Default line: 9600 baud. HDT is 19 bytes, so 20 Hz fills 40 % of 9600 baud
// (79 % of 4800); HDG is 29 bytes, 60 % at 20 Hz, which 4800 could not carry.
#include <cstdint>
#include <string>

#include "hostsim/sensors/uart.hpp"
#include "hostsim/world/rng.hpp"
#include "hostsim/world/world.hpp"

namespace ugv::hostsim::sensors {

struct CompassParams {
  enum class Sentence { Hdt, Hdg };
  Sentence sentence = Sentence::Hdt;
  double rate_hz = 20.0;
  uint32_t baud = 9600;
  double noise_sigma_deg = 0.3;
  double current_bias_deg_per_a = 0.2;
  double wander_sigma_deg = 0.0;
  double wander_tau_s = 10.0;
  double deviation_deg = 0.0;  // HDG only: the uncorrected deviation of the installation
  double variation_deg = 4.4;  // the site's declination, east positive (thesis §7.2.1: 4.4° E)
  double latency_s = 0.002;    // sample → first byte
  int decimals = 1;
};

// The sentence for a true heading with a measurement error added (degrees).
std::string compass_sentence(const CompassParams& p, double true_heading_deg, double error_deg);
// Longest sentence of the chosen kind, in bytes (for line-load checks).
size_t compass_max_sentence_bytes(const CompassParams& p);

class Compass final : public SerialDevice {
 public:
  Compass(const CompassParams& p, const world::WorldView& world, world::Rng rng);
  void poll(int64_t t_ns, std::vector<uint8_t>& out) override;
  uint32_t baud() const override { return uart_.baud(); }
  uint64_t sentences_sent() const { return epoch_; }

 private:
  int64_t epoch_time_ns(uint64_t k) const;

  CompassParams p_;
  const world::WorldView& world_;
  world::Rng rng_;
  world::GaussMarkov wander_;
  UartTx uart_;
  uint64_t epoch_ = 0;  // next epoch to send
  int64_t next_send_ns_ = INT64_MIN;  // when it is sent; INT64_MIN: not worked out yet
};

}  // namespace ugv::hostsim::sensors
