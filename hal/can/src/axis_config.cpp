#include "tissueq/hal_can/axis_config.hpp"

#include <cmath>
#include <cstring>

#include "tissueq/firmware_if/bus_load.hpp"

namespace tissueq::hal_can {

namespace {
constexpr double kI32Max = 2147483647.0;
constexpr double kI32Min = -2147483648.0;

double raw_counts(const AxisConfig& a, double metres) noexcept {
  return static_cast<double>(a.offset_counts) +
         static_cast<double>(a.sign) * std::round(metres * a.counts_per_m);
}

bool positive(double v) noexcept {
  return std::isfinite(v) && v > 0.0;
}

// The jaw settings against every jaw axis' travel (none: nothing to check).
bool jaw_fits(const CanArmConfig& c, const kinematics::ArmKinematics& kin) noexcept {
  const JawConfig& j = c.jaw;
  for (int g = 0; g < rt::kGraspers; ++g) {
    const int a = kin.jaw_axis(g);
    if (a < 0) continue;
    const AxisConfig& ax = c.axes[static_cast<std::size_t>(a)];
    for (double v : {j.closed, j.open})
      if (!std::isfinite(v) || v < ax.min_m || v > ax.max_m) return false;
    if (!positive(j.speed) || !positive(j.tolerance) || j.close_timeout_us == 0) return false;
  }
  return true;
}
}  // namespace

std::uint16_t consumer_time_ms(const CanArmConfig& c) noexcept {
  if (c.master_heartbeat_timeout_ms != 0) return c.master_heartbeat_timeout_ms;
  const std::uint64_t ms = (static_cast<std::uint64_t>(c.heartbeat_timeout_us) + 999u) / 1000u;
  return static_cast<std::uint16_t>(ms > 65535u ? 65535u : ms);
}

double heartbeat_load(const CanArmConfig& c) noexcept {
  if (c.master_heartbeat_ms == 0) return 0.0;
  // One 1-byte frame per heartbeat period on top of the cycle's frames.
  return static_cast<double>(firmware_if::worst_case_frame_bits(1)) * 1000.0 /
         static_cast<double>(c.master_heartbeat_ms) / c.bitrate;
}

std::uint32_t min_period_us(const CanArmConfig& c) noexcept {
  return firmware_if::min_period_us(c.axis_count, c.bitrate, heartbeat_load(c));
}

rt::Status validate(const CanArmConfig& c) noexcept {
  const auto bad = rt::Status::error(rt::Reason::kInvalidArgument);
  kinematics::ArmKinematics kin;
  if (c.axis_count < 1 || c.axis_count > hal::kMaxAxes || !kin.configure(c.kinematics) ||
      kin.axes() != c.axis_count)
    return bad;
  const auto n = static_cast<std::size_t>(c.axis_count);
  for (std::size_t i = 0; i < n; ++i) {
    const AxisConfig& a = c.axes[i];
    if (a.node < 1 || a.node > 127) return bad;
    for (std::size_t j = 0; j < i; ++j)
      if (c.axes[j].node == a.node) return bad;
    if (!std::isfinite(a.counts_per_m) || a.counts_per_m <= 0.0) return bad;
    if (a.sign != 1 && a.sign != -1) return bad;
    if (!std::isfinite(a.min_m) || !std::isfinite(a.max_m) || a.min_m >= a.max_m) return bad;
    for (double m : {a.min_m, a.max_m}) {
      const double r = raw_counts(a, m);
      if (r > kI32Max || r < kI32Min) return bad;
    }
  }
  if (!jaw_fits(c, kin)) return bad;
  if (c.period_us == 0 || c.heartbeat_ms == 0 || c.following_error_window == 0) return bad;
  if (c.heartbeat_timeout_us <= static_cast<std::uint32_t>(c.heartbeat_ms) * 1000u) return bad;
  const double hz = 1.0e6 / static_cast<double>(c.period_us);
  const firmware_if::BusLoad load = firmware_if::bus_load(c.axis_count, hz, c.bitrate);
  if (!load.fits) return bad;
  if (c.master_heartbeat_ms != 0) {
    if (c.master_node < 1 || c.master_node > 127) return bad;
    for (std::size_t i = 0; i < n; ++i)
      if (c.axes[i].node == c.master_node) return bad;
    const std::uint64_t timeout_us = 1000ull * consumer_time_ms(c);
    if (timeout_us <= 1000ull * c.master_heartbeat_ms + c.period_us) return bad;
    if (load.load + heartbeat_load(c) > firmware_if::kMaxBusLoad) return bad;
  }
  return rt::Status::ok();
}

rt::Status to_counts(const AxisConfig& a, double metres, std::int32_t& counts) noexcept {
  if (!std::isfinite(metres)) return rt::Status::error(rt::Reason::kInvalidArgument);
  if (metres < a.min_m || metres > a.max_m) return rt::Status::error(rt::Reason::kOutOfRange);
  counts = static_cast<std::int32_t>(raw_counts(a, metres));
  return rt::Status::ok();
}

double to_metres(const AxisConfig& a, std::int32_t counts) noexcept {
  return static_cast<double>(a.sign) *
         (static_cast<double>(counts) - static_cast<double>(a.offset_counts)) / a.counts_per_m;
}

void limit_counts(const AxisConfig& a, std::int32_t& lo, std::int32_t& hi) noexcept {
  const auto c1 = static_cast<std::int32_t>(raw_counts(a, a.min_m));
  const auto c2 = static_cast<std::int32_t>(raw_counts(a, a.max_m));
  lo = c1 < c2 ? c1 : c2;
  hi = c1 < c2 ? c2 : c1;
}

void set_axis_eds(AxisEds& e, const firmware_if::DriveFacts& facts, const char* file) noexcept {
  e.facts = facts;
  e.file.fill('\0');
  if (file != nullptr) std::strncpy(e.file.data(), file, e.file.size() - 1);
}

}  // namespace tissueq::hal_can
