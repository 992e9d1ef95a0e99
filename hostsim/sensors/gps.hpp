#pragma once
// A GPS receiver streaming NMEA GGA + RMC (the thesis's NovAtel OEM4 rover).
//
// Epoch k is at k / rate_hz; its position is the antenna's true position at
// that instant plus the error of the current solution, mapped to WGS84 by a
// GeoMapping, and both sentences go out latency_s later.
//
// Error: per axis (north, east) σ · x, x a unit first-order Gauss–Markov
// process with the solution's time constant, so the error wanders slowly as a
// receiver's does. σ by solution (GGA quality):
//   single        1    σ 1.0 m  (±2 m at 2σ, thesis §7.2.2.3)
//   differential  2    σ 0.85 m (80–150 cm CEP, the "pseudo-correction" of §7.4.3)
//   RTK float     5    σ 0.15 m (±0.3 m, §7.2.2.6)
//   RTK fixed     4    σ 0.017 m static (2 cm CEP) rising to 0.106 m (12.5 cm CEP,
//                      the thesis's 10–15 cm moving) at moving_speed_mps
// (CEP = 1.1774 σ for a circular Gaussian.)
//
// mode "rtk": fixed, dropping to float (or differential: drop_to) as soon as
// the turn rate exceeds drop_turn_rate_deg_s, and back to fixed once the turn
// rate has stayed below it for a recovery time drawn uniformly in
// [recover_min_s, recover_max_s] at each drop (thesis §7.4.3: 3–5 s). The turn
// rate is checked every millisecond between epochs, so a short sharp turn is
// not missed at 2 Hz.
#include <cstdint>
#include <string>

#include "hostsim/sensors/geo_mapping.hpp"
#include "hostsim/sensors/uart.hpp"
#include "hostsim/world/rng.hpp"
#include "hostsim/world/world.hpp"

namespace ugv::hostsim::sensors {

enum class GpsSolution { Single = 1, Differential = 2, RtkFixed = 4, RtkFloat = 5 };

struct GpsErrorModel {
  double sigma_m;
  double tau_s;
};

struct GpsParams {
  enum class Mode { Single, Differential, RtkFloat, Rtk };
  Mode mode = Mode::Rtk;
  double rate_hz = 10.0;
  uint32_t baud = 115200;
  std::string talker = "GP";
  // Digits after the minutes' point: 4 is common (0.0001' = 18.5 cm of
  // latitude); NovAtel's high-precision GGA (GPGGARTK) prints 7 and more.
  int minute_decimals = 4;
  double latency_s = 0.02;
  double antenna_forward_m = 0.0;
  GpsErrorModel single{1.0, 60.0};
  GpsErrorModel differential{0.85, 30.0};
  GpsErrorModel rtk_float{0.15, 10.0};
  GpsErrorModel fixed_static{0.017, 30.0};
  GpsErrorModel fixed_moving{0.106, 5.0};
  double moving_speed_mps = 0.1;
  double drop_turn_rate_deg_s = 20.0;
  GpsSolution drop_to = GpsSolution::RtkFloat;
  double recover_min_s = 3.0;
  double recover_max_s = 5.0;
  double speed_sigma_mps = 0.02;
  double altitude_m = 183.0;           // antenna above mean sea level
  double geoid_separation_m = -26.0;   // geoid above the ellipsoid
  double variation_deg = 4.4;          // RMC magnetic variation (the site's declination)
  double hdop = 0.9;
  int satellites = 10;
  int station_id = 0;                  // differential reference station (RTK and differential)
  int64_t start_utc_ms = 1239811200000;  // 2009-04-15T16:00:00Z
};

// Longest GGA + RMC pair, in bytes (for line-load checks).
size_t gps_max_epoch_bytes(const GpsParams& p);

class Gps final : public SerialDevice {
 public:
  Gps(const GpsParams& p, const world::WorldView& world, const GeoMapping& geo, world::Rng rng);
  void poll(int64_t t_ns, std::vector<uint8_t>& out) override;
  uint32_t baud() const override { return uart_.baud(); }

  // The solution of the last epoch sent, and its position error (north, east).
  GpsSolution solution() const { return solution_; }
  Eigen::Vector2d last_error_m() const { return last_error_m_; }
  uint64_t epochs_sent() const { return epoch_; }

  // GGA and RMC of one epoch (exposed for tests).
  std::string format_epoch(int64_t t_ns, const LatLon& ll, GpsSolution q, double speed_mps, double course_deg) const;

 private:
  int64_t epoch_time_ns(uint64_t k) const;
  void update_solution(int64_t from_ns, int64_t to_ns);
  GpsErrorModel model(GpsSolution q, double speed_mps) const;

  GpsParams p_;
  const world::WorldView& world_;
  const GeoMapping& geo_;
  world::Rng rng_;
  world::GaussMarkov north_, east_;
  UartTx uart_;
  uint64_t epoch_ = 0;
  int64_t next_send_ns_ = INT64_MIN;  // when epoch_ is sent; INT64_MIN: not worked out yet
  GpsSolution solution_;
  int64_t last_violation_ns_ = 0;
  double recover_s_ = 0.0;
  int64_t checked_until_ns_ = -1;  // turn rate checked up to this time
  Eigen::Vector2d last_error_m_{0.0, 0.0};
};

}  // namespace ugv::hostsim::sensors
