#include "hostsim/sensors/compass.hpp"

#include <cmath>

#include "hostsim/sensors/nmea_format.hpp"
#include "msg/units.hpp"

namespace ugv::hostsim::sensors {

namespace {

// Into [0, 360) as printed with `decimals` digits: 359.96 with one decimal is
// 0.0, not 360.0.
double wrap_printed_deg(double deg, int decimals) {
  double d = std::fmod(deg, 360.0);
  if (d < 0.0) d += 360.0;
  const double scale = std::pow(10.0, decimals);
  if (std::llround(d * scale) >= std::llround(360.0 * scale)) d = 0.0;
  return d;
}

std::string signed_field(double deg, int decimals, char& hemisphere) {
  hemisphere = deg < 0.0 ? 'W' : 'E';
  return nmea::fixed(std::abs(deg), decimals);
}

}  // namespace

std::string compass_sentence(const CompassParams& p, double true_heading_deg, double error_deg) {
  const double measured_true = true_heading_deg + error_deg;
  if (p.sentence == CompassParams::Sentence::Hdt) {
    return nmea::sentence("HCHDT," + nmea::fixed(wrap_printed_deg(measured_true, p.decimals), p.decimals) + ",T");
  }
  const double magnetic = measured_true - p.deviation_deg - p.variation_deg;
  char dev_ew, var_ew;
  const std::string dev = signed_field(p.deviation_deg, 1, dev_ew);
  const std::string var = signed_field(p.variation_deg, 1, var_ew);
  return nmea::sentence("HCHDG," + nmea::fixed(wrap_printed_deg(magnetic, p.decimals), p.decimals) + "," + dev + "," +
                        dev_ew + "," + var + "," + var_ew);
}

size_t compass_max_sentence_bytes(const CompassParams& p) {
  // The widest heading has three integer digits (deviation and variation are
  // fixed by the scenario).
  return compass_sentence(p, 359.0 + p.deviation_deg + p.variation_deg, 0.0).size();
}

Compass::Compass(const CompassParams& p, const world::WorldView& world, world::Rng rng)
    : p_(p), world_(world), rng_(rng), wander_(rng_), uart_(p.baud) {}

int64_t Compass::epoch_time_ns(uint64_t k) const {
  return std::llround(static_cast<double>(k) * 1e9 / p_.rate_hz);
}

void Compass::poll(int64_t t_ns, std::vector<uint8_t>& out) {
  if (t_ns < next_send_ns_) {  // most ticks: no sample is due
    uart_.deliver(t_ns, out);
    return;
  }
  const int64_t latency_ns = std::llround(p_.latency_s * 1e9);
  while (epoch_time_ns(epoch_) + latency_ns <= t_ns) {
    const int64_t t_sample = epoch_time_ns(epoch_);
    const world::VehicleState s = world_.state_at(t_sample);
    if (epoch_ > 0) wander_.advance(rng_, 1.0 / p_.rate_hz, p_.wander_tau_s);
    const double error_deg = p_.current_bias_deg_per_a * s.motor_current_a +
                             p_.wander_sigma_deg * wander_.value() + rng_.normal(0.0, p_.noise_sigma_deg);
    uart_.send(compass_sentence(p_, s.pose.heading_rad * 180.0 / msg::kPi, error_deg), t_sample + latency_ns);
    ++epoch_;
  }
  next_send_ns_ = epoch_time_ns(epoch_) + latency_ns;
  uart_.deliver(t_ns, out);
}

}  // namespace ugv::hostsim::sensors
