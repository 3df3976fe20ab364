#include "latent/core/screen.hpp"

#include <cmath>
#include <string>

#include "latent/core/error.hpp"
#include "latent/core/message.hpp"

namespace latent {

ScreenSummary screen_series(std::span<const double> x, std::string_view name,
                            std::string_view context, const ScreenOptions& opt) {
  const std::string who = std::string(context) + ": " + std::string(name);
  ScreenSummary s;
  double first = 0.0;
  bool varies = false;
  double sum = 0.0;  // |v| ≤ 2^480 once screened: a double sum of < 2^540 terms cannot overflow
  if (!opt.allow_missing) {
    // Fast path (one branch-free pass; the slow loop below runs only to name a bad sample).
    double z = 0.0, mx = 0.0;
    std::size_t differ = 0;
    first = x.empty() ? 0.0 : x[0];
    for (const double v : x) {
      z += v * 0.0;  // 0 for finite v, NaN for ±inf/NaN
      mx = std::abs(v) > mx ? std::abs(v) : mx;
      differ += v != first;
      sum += v;
    }
    if (z == 0.0) {
      s.observed = x.size();
      s.max_abs = mx;
      varies = differ > 0;
      if (mx > opt.max_abs)
        for (std::size_t i = 0; i < x.size(); ++i)
          if (std::abs(x[i]) == mx) {
            s.max_abs_index = i;
            break;
          }
    }
  }
  if (s.observed == 0) {
    sum = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double v = x[i];
      if (std::isnan(v) && opt.allow_missing) continue;
      if (!std::isfinite(v))
        throw InvalidArgument(who + "[" + std::to_string(i) + "] = " + format_number(v) +
                              (opt.allow_missing ? ", expected a finite value or NaN (missing)"
                                                 : ", expected a finite number"));
      if (s.observed == 0) first = v;
      varies = varies || v != first;
      ++s.observed;
      sum += v;
      if (std::abs(v) > s.max_abs) {
        s.max_abs = std::abs(v);
        s.max_abs_index = i;
      }
    }
  }
  if (s.observed < opt.min_observed)
    throw InvalidArgument(who + " has " + std::to_string(s.observed) +
                          (opt.allow_missing ? " observed" : "") + " samples, expected at least " +
                          std::to_string(opt.min_observed));
  if (s.max_abs > opt.max_abs)
    throw InvalidArgument(who + ": largest |value| " + format_number(s.max_abs) + " at index " +
                          std::to_string(s.max_abs_index) + ", above the limit " +
                          format_number(opt.max_abs) +
                          " (squares and differences of such values overflow double precision); "
                          "rescale the series (e.g. change its unit)");
  if (opt.reject_constant && !varies)
    throw InvalidArgument(who + ": constant series: every observed value is " +
                          format_number(first) +
                          "; expected a series that varies (a constant has no noise to model)");
  s.mean = s.observed ? sum / static_cast<double>(s.observed) : 0.0;
  return s;
}

}  // namespace latent
