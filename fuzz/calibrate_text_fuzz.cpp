// libFuzzer target for the text that `latent imu` and `allan --slopes` parse: the Allan-slope range
// list ("WN:1-14,RW:18-22"), IMU column names and unit spellings. The first byte picks the parser;
// each must either accept (with its invariants holding) or throw InvalidArgument, never crash.
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "latent/calibrate/allan_slope.hpp"
#include "latent/calibrate/imu_columns.hpp"
#include "latent/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  using namespace latent::calibrate;
  try {
    switch (data[0] % 3) {
      case 0: {
        const auto ranges = parse_slope_ranges(text);
        std::set<SlopeTerm> terms;
        for (const auto& r : ranges) {
          if (r.first < 1 || r.first > r.last) __builtin_trap();
          if (!terms.insert(r.term).second) __builtin_trap();
        }
        break;
      }
      case 1: {
        std::vector<std::string> names;
        std::string cur;
        for (char c : text) {
          if (c == '\n') {
            names.push_back(cur);
            cur.clear();
          } else {
            cur += c;
          }
        }
        names.push_back(cur);
        const auto axes = detect_imu_axes(names);
        std::set<std::pair<Sensor, char>> seen;
        for (const auto& a : axes) {
          if (a.column >= names.size()) __builtin_trap();
          if (!seen.insert({a.sensor, a.axis}).second) __builtin_trap();
        }
        break;
      }
      default: {
        for (Sensor s : {Sensor::gyro, Sensor::accel}) {
          try {
            const double k = si_factor(text, s);
            if (!(k > 0.0)) __builtin_trap();
          } catch (const latent::InvalidArgument&) {
          }
        }
      }
    }
  } catch (const latent::InvalidArgument&) {
  }
  return 0;
}
