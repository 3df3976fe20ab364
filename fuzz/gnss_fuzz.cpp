// libFuzzer target for the GNSS series readers (gnss.hpp, docs/data.md "GNSS coordinate series").
// The first byte picks what is parsed, the rest is the text:
//   bits 0-2: 0 detect, 1 .mom, 2 .tenv3, 3 .pos, 4 CSV (parse_gnss with that format),
//             5 NGL steps file (station: the first word of the text), 6 parse_epoch_mjd,
//             7 ngl_date_to_mjd;
//   bits 3-4: the component (none, north, east, up), so that every format runs with and without;
//   bits 5-7: the file name (its extension drives detection; ".gz" and upper case included).
// Only the documented exceptions may escape (IoError: content; InvalidArgument: options), and what
// is returned must keep the header's promises (strictly increasing finite epochs, one value and
// sigma per epoch, sorted unique offsets, sorted steps).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "latent/core/error.hpp"
#include "latent/io/gnss.hpp"

namespace {

using namespace latent::io;

void check_series(const GnssSeries& s) {
  const std::size_t n = s.mjd.size();
  if (n == 0 || s.value.size() != n) __builtin_trap();
  if (!s.sigma.empty() && s.sigma.size() != n) __builtin_trap();
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(s.mjd[i]) || !std::isfinite(s.value[i])) __builtin_trap();
    if (i > 0 && !(s.mjd[i] > s.mjd[i - 1])) __builtin_trap();
  }
  for (double v : s.sigma) {
    if (!(v >= 0.0) || !std::isfinite(v)) __builtin_trap();
  }
  for (std::size_t i = 1; i < s.offsets_mjd.size(); ++i) {
    if (!(s.offsets_mjd[i] > s.offsets_mjd[i - 1])) __builtin_trap();
  }
  if (!(s.sampling_period_days > 0.0) || !std::isfinite(s.sampling_period_days)) __builtin_trap();
  if (s.format == GnssFormat::detect) __builtin_trap();
  const bool three = s.format == GnssFormat::tenv3 || s.format == GnssFormat::pos;
  if (three != !s.sigma.empty()) __builtin_trap();
}

void check_steps(const std::vector<GnssStep>& steps) {
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const GnssStep& s = steps[i];
    if (!std::isfinite(s.mjd) || s.code < 1 || s.code > 3) __builtin_trap();
    if (s.earthquake != (s.code == 2)) __builtin_trap();
    if (i > 0 && s.mjd < steps[i - 1].mjd) __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static constexpr const char* names[] = {"f.mom", "f.tenv3", "f.pos",    "f.csv",
                                          "f.txt", "f",       "f.csv.gz", "F.MOM"};
  static constexpr GnssComponent components[] = {GnssComponent::none, GnssComponent::north,
                                                 GnssComponent::east, GnssComponent::up};
  const std::uint8_t sel = data[0];
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  const std::string_view name = names[(sel >> 5) & 7];
  try {
    const int mode = sel & 7;
    if (mode <= 4) {
      GnssReadOptions o;
      static constexpr GnssFormat formats[] = {GnssFormat::detect, GnssFormat::mom,
                                               GnssFormat::tenv3, GnssFormat::pos, GnssFormat::csv};
      o.format = formats[mode];
      o.component = components[(sel >> 3) & 3];
      check_series(parse_gnss(text, name, o));
    } else if (mode == 5) {
      std::size_t b = text.find_first_not_of(" \t\r\n");
      std::string_view station = "X";
      if (b != std::string_view::npos) {
        const std::size_t e = text.find_first_of(" \t\r\n", b);
        station = text.substr(b, e == std::string_view::npos ? e : e - b);
      }
      check_steps(parse_ngl_steps(text, name, station));
    } else if (mode == 6) {
      const double mjd = parse_epoch_mjd(text);
      if (!(mjd >= 0.0 && mjd < 100001.0)) __builtin_trap();
    } else {
      const double mjd = ngl_date_to_mjd(text);
      if (!(mjd >= civil_to_mjd(1950, 1, 1) && mjd <= civil_to_mjd(2049, 12, 31))) __builtin_trap();
    }
  } catch (const latent::IoError&) {
  } catch (const latent::InvalidArgument&) {
  }
  return 0;
}
