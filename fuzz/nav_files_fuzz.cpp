// libFuzzer target for the navigation file readers (docs/navigation.md): reference trajectories
// (then their spline interpolant, evaluated at both ends and the middle), IMU sample files and
// GNSS fix files. The first byte picks the reader, the rest is the file content (written to a
// per-process temporary file, since the readers take paths). Only the documented exceptions may
// escape: IoError (content) and InvalidArgument (columns, epochs, time order, pitch).
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "latent/core/error.hpp"
#include "latent/nav/ins_run.hpp"
#include "latent/nav/trajectory.hpp"

namespace {

const std::filesystem::path& scratch() {
  static const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                         ("latent_nav_fuzz_" + std::to_string(::getpid()) + ".csv");
  return p;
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
    switch (sel % 3) {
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
      default:
        (void)latent::nav::read_gnss(scratch());
    }
  } catch (const latent::IoError&) {
  } catch (const latent::InvalidArgument&) {
  }
  return 0;
}
