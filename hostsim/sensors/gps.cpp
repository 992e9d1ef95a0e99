#include "hostsim/sensors/gps.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hostsim/sensors/nmea_format.hpp"
#include "msg/units.hpp"

namespace ugv::hostsim::sensors {

namespace {
constexpr double kKnotsPerMps = 3600.0 / 1852.0;

GpsSolution initial_solution(GpsParams::Mode m) {
  switch (m) {
    case GpsParams::Mode::Single: return GpsSolution::Single;
    case GpsParams::Mode::Differential: return GpsSolution::Differential;
    case GpsParams::Mode::RtkFloat: return GpsSolution::RtkFloat;
    case GpsParams::Mode::Rtk: break;
  }
  return GpsSolution::RtkFixed;
}

std::string ew_field(double deg, char& hemisphere) {
  hemisphere = deg < 0.0 ? 'W' : 'E';
  return nmea::fixed(std::abs(deg), 1);
}
}  // namespace

size_t gps_max_epoch_bytes(const GpsParams& p) {
  // Widest fields: a three-digit longitude, course 359.9, a two-digit speed in knots.
  std::string g = "GGA,hhmmss.ss,", r = "RMC,hhmmss.ss,A,";
  const std::string lat = nmea::latitude_field(-89.9, p.minute_decimals) + ",S,";
  const std::string lon = nmea::longitude_field(-179.9, p.minute_decimals) + ",W,";
  char vh;
  g = p.talker + g + lat + lon + "5," + std::to_string(p.satellites) + "," + nmea::fixed(p.hdop, 1) + "," +
      nmea::fixed(p.altitude_m, 2) + ",M," + nmea::fixed(p.geoid_separation_m, 2) + ",M,99.0,1023";
  r = p.talker + r + lat + lon + "99.999,359.9,311299," + ew_field(p.variation_deg, vh) + ",E,D";
  return nmea::sentence(g).size() + nmea::sentence(r).size();
}

Gps::Gps(const GpsParams& p, const world::WorldView& world, const GeoMapping& geo, world::Rng rng)
    : p_(p),
      world_(world),
      geo_(geo),
      rng_(rng),
      north_(rng_),
      east_(rng_),
      uart_(p.baud),
      solution_(initial_solution(p.mode)) {}

int64_t Gps::epoch_time_ns(uint64_t k) const { return std::llround(static_cast<double>(k) * 1e9 / p_.rate_hz); }

GpsErrorModel Gps::model(GpsSolution q, double speed_mps) const {
  switch (q) {
    case GpsSolution::Single: return p_.single;
    case GpsSolution::Differential: return p_.differential;
    case GpsSolution::RtkFloat: return p_.rtk_float;
    case GpsSolution::RtkFixed: break;
  }
  const double f = p_.moving_speed_mps > 0.0 ? std::min(1.0, std::abs(speed_mps) / p_.moving_speed_mps) : 1.0;
  return {p_.fixed_static.sigma_m + f * (p_.fixed_moving.sigma_m - p_.fixed_static.sigma_m),
          p_.fixed_static.tau_s + f * (p_.fixed_moving.tau_s - p_.fixed_static.tau_s)};
}

void Gps::update_solution(int64_t from_ns, int64_t to_ns) {
  if (p_.mode != GpsParams::Mode::Rtk) return;
  const double limit_radps = p_.drop_turn_rate_deg_s * msg::kPi / 180.0;
  constexpr int64_t kCheck_ns = 1'000'000;
  // On the millisecond grid, so the check does not depend on the epoch times.
  const int64_t first = (std::max<int64_t>(0, from_ns) + kCheck_ns - 1) / kCheck_ns * kCheck_ns;
  for (int64_t t = first; t <= to_ns; t += kCheck_ns) {
    if (std::abs(world_.state_at(t).yaw_rate_radps) > limit_radps) {
      if (solution_ == GpsSolution::RtkFixed) {
        solution_ = p_.drop_to;
        recover_s_ = rng_.uniform(p_.recover_min_s, p_.recover_max_s);
      }
      last_violation_ns_ = t;
    } else if (solution_ != GpsSolution::RtkFixed &&
               static_cast<double>(t - last_violation_ns_) >= recover_s_ * 1e9) {
      solution_ = GpsSolution::RtkFixed;
    }
  }
}

std::string Gps::format_epoch(int64_t t_ns, const LatLon& ll, GpsSolution q, double speed_mps,
                              double course_deg) const {
  const int64_t utc_ms = p_.start_utc_ms + t_ns / 1'000'000;
  const std::string time = nmea::utc_time_field(utc_ms, 2);
  const std::string lat =
      nmea::latitude_field(ll.lat_deg, p_.minute_decimals) + "," + nmea::latitude_hemisphere(ll.lat_deg);
  const std::string lon =
      nmea::longitude_field(ll.lon_deg, p_.minute_decimals) + "," + nmea::longitude_hemisphere(ll.lon_deg);
  const bool differential = q != GpsSolution::Single;
  char station[8];
  std::snprintf(station, sizeof station, "%04d", p_.station_id);
  const std::string gga = p_.talker + "GGA," + time + "," + lat + "," + lon + "," +
                          std::to_string(static_cast<int>(q)) + "," + std::to_string(p_.satellites) + "," +
                          nmea::fixed(p_.hdop, 1) + "," + nmea::fixed(p_.altitude_m, 2) + ",M," +
                          nmea::fixed(p_.geoid_separation_m, 2) + ",M," + (differential ? "1.0" : "") + "," +
                          (differential ? station : "");
  char var_ew;
  const std::string var = ew_field(p_.variation_deg, var_ew);
  double course = std::fmod(course_deg, 360.0);
  if (course < 0.0) course += 360.0;
  if (std::llround(course * 10.0) >= 3600) course = 0.0;
  const std::string rmc = p_.talker + "RMC," + time + ",A," + lat + "," + lon + "," +
                          nmea::fixed(speed_mps * kKnotsPerMps, 3) + "," + nmea::fixed(course, 1) + "," +
                          nmea::utc_date_field(utc_ms) + "," + var + "," + var_ew + "," + (differential ? "D" : "A");
  return nmea::sentence(gga) + nmea::sentence(rmc);
}

void Gps::poll(int64_t t_ns, std::vector<uint8_t>& out) {
  if (t_ns < next_send_ns_) {  // most ticks: no epoch is due
    uart_.deliver(t_ns, out);
    return;
  }
  const int64_t latency_ns = std::llround(p_.latency_s * 1e9);
  while (epoch_time_ns(epoch_) + latency_ns <= t_ns) {
    const int64_t te = epoch_time_ns(epoch_);
    update_solution(checked_until_ns_ + 1, te);
    checked_until_ns_ = te;
    const world::VehicleState s = world_.state_at(te);
    const GpsErrorModel m = model(solution_, s.speed_mps);
    if (epoch_ > 0) {
      north_.advance(rng_, 1.0 / p_.rate_hz, m.tau_s);
      east_.advance(rng_, 1.0 / p_.rate_hz, m.tau_s);
    }
    last_error_m_ = {m.sigma_m * north_.value(), m.sigma_m * east_.value()};
    const Eigen::Vector2d antenna = world::to_world(s.pose, {p_.antenna_forward_m, 0.0});
    const LatLon ll = geo_.to_latlon(antenna + last_error_m_);
    const double speed = std::max(0.0, std::abs(s.speed_mps) + rng_.normal(0.0, p_.speed_sigma_mps));
    const double course_deg = s.pose.heading_rad * 180.0 / msg::kPi + (s.speed_mps < 0.0 ? 180.0 : 0.0);
    uart_.send(format_epoch(te, ll, solution_, speed, course_deg), te + latency_ns);
    ++epoch_;
  }
  next_send_ns_ = epoch_time_ns(epoch_) + latency_ns;
  uart_.deliver(t_ns, out);
}

}  // namespace ugv::hostsim::sensors
