// libFuzzer target for the navigation file readers (docs/navigation.md): reference trajectories
// (then their spline interpolant, evaluated at both ends and the middle), IMU sample files, GNSS
// fix files, and the RTKLIB readers (rtklib.hpp): time tags (then rtklib_time_at over increasing
// offsets), .pos solutions and raw IMU CSV logs. The first byte picks the reader (selector % 6:
// 0 trajectory, 1 IMU, 2 GNSS, 3 RTKLIB tag, 4 RTKLIB .pos, 5 RTKLIB IMU CSV), the rest is the
// file content (written to a per-process temporary file, since the readers take paths). Only the
// documented exceptions may escape: IoError (content) and InvalidArgument (columns, epochs, time
// order, pitch, ranges).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "latent/core/error.hpp"
#include "latent/nav/ins_run.hpp"
#include "latent/nav/rtklib.hpp"
#include "latent/nav/trajectory.hpp"

namespace {

const std::filesystem::path& scratch() {
  static const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                         ("latent_nav_fuzz_" + std::to_string(::getpid()) + ".csv");
  return p;
}

void check_time_tag(const latent::nav::RtklibTimeTag& tag) {
  if (tag.tick_ms.size() != tag.file_pos.size()) __builtin_trap();
  for (std::size_t i = 1; i < tag.tick_ms.size(); ++i)
    if (tag.tick_ms[i] < tag.tick_ms[i - 1] || tag.file_pos[i] < tag.file_pos[i - 1])
      __builtin_trap();
  if (tag.tick_ms.empty()) return;
  // Offsets in increasing order: before, at, between and after the records.
  std::vector<std::uint64_t> offsets = {0};
  for (const std::uint32_t p : tag.file_pos) {
    if (p > 0) offsets.push_back(std::uint64_t{p} - 1);
    offsets.push_back(p);
    offsets.push_back(std::uint64_t{p} + 1);
  }
  offsets.push_back(std::uint64_t{1} << 33);
  std::sort(offsets.begin(), offsets.end());
  double prev = -INFINITY;
  for (const std::uint64_t b : offsets) {
    const double t = latent::nav::rtklib_time_at(tag, b);
    if (!(t >= prev)) __builtin_trap();  // monotone, never NaN
    prev = t;
  }
  const double first = tag.start_gpst_s + tag.tick_ms.front() * 1e-3;
  const double last = tag.start_gpst_s + tag.tick_ms.back() * 1e-3;
  // Before the first record: its time; past the last: clamped to the last.
  const auto off = [](double a, double b) { return std::abs(a - b) > 1e-9 * (1 + std::abs(b)); };
  if (off(latent::nav::rtklib_time_at(tag, 0), first)) __builtin_trap();
  if (off(latent::nav::rtklib_time_at(tag, std::uint64_t{1} << 33), last)) __builtin_trap();
}

void check_solutions(const std::vector<latent::nav::RtklibSolution>& s) {
  if (s.empty()) __builtin_trap();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto& x = s[i];
    if (i > 0 && !(x.gpst_s > s[i - 1].gpst_s)) __builtin_trap();
    if (!(x.lat_deg >= -90 && x.lat_deg <= 90 && x.lon_deg >= -180 && x.lon_deg <= 180))
      __builtin_trap();
    if (x.q < 1 || x.q > 6 || x.ns < 0) __builtin_trap();
    if (x.velocity_neu.has_value() != x.velocity_sd_neu.has_value()) __builtin_trap();
    if (x.velocity_sd_cross_ne_eu_un && !x.velocity_neu) __builtin_trap();
    if (!std::isfinite(x.gpst_s) || !x.sd_neu.allFinite()) __builtin_trap();
  }
}

void check_imu_log(const latent::nav::RtklibImuLog& log) {
  const std::size_t n = log.tick_ms.size();
  if (n == 0 || log.accel_g.size() != n || log.gyro_deg_s.size() != n ||
      log.byte_offset.size() != n || log.crlf_offset.size() != n)
    __builtin_trap();
  if (log.dropped_first > 1 || log.dropped_last > 1) __builtin_trap();
  for (std::size_t i = 0; i < n; ++i) {
    if (log.crlf_offset[i] < log.byte_offset[i]) __builtin_trap();
    if (!log.accel_g[i].allFinite() || !log.gyro_deg_s[i].allFinite()) __builtin_trap();
    if (i > 0 &&
        (log.tick_ms[i] <= log.tick_ms[i - 1] || log.byte_offset[i] <= log.byte_offset[i - 1] ||
         log.crlf_offset[i] <= log.crlf_offset[i - 1]))
      __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t sel = data[0];
  {
    std::ofstream f(scratch(), std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    switch (sel % 6) {
      case 0: {
        latent::nav::TrajectoryReadOptions o;
        const auto t = latent::nav::read_trajectory(scratch(), o);
        // Invariants: one position and attitude per epoch, strictly increasing time.
        if (t.position.size() != t.size() || t.attitude.size() != t.size()) __builtin_trap();
        for (std::size_t i = 1; i < t.size(); ++i)
          if (!(t.time_s[i] > t.time_s[i - 1])) __builtin_trap();
        const latent::nav::TrajectoryInterpolant s(t);
        for (const double x : {s.start_s(), 0.5 * (s.start_s() + s.end_s()), s.end_s()}) {
          (void)s.position(x);
          (void)s.velocity_n(x);
          (void)s.attitude(x);
        }
        break;
      }
      case 1: {
        const auto imu = latent::nav::read_imu(scratch());
        if (imu.gyro_rad_s.size() != imu.time_s.size() ||
            imu.accel_m_s2.size() != imu.time_s.size())
          __builtin_trap();
        break;
      }
      case 2:
        (void)latent::nav::read_gnss(scratch());
        break;
      case 3:
        check_time_tag(latent::nav::read_rtklib_time_tag(scratch()));
        break;
      case 4:
        check_solutions(latent::nav::read_rtklib_pos(scratch()));
        break;
      default:
        check_imu_log(latent::nav::read_rtklib_imu_csv(scratch()));
    }
  } catch (const latent::IoError&) {
  } catch (const latent::InvalidArgument&) {
  }
  return 0;
}
