// The NGL steps file (steps.txt): equipment changes and earthquakes per station.
#include <algorithm>

#include "io/file_bytes.hpp"
#include "io/gnss_detail.hpp"
#include "latent/core/error.hpp"
#include "latent/io/gnss.hpp"

namespace latent::io {

std::vector<GnssStep> parse_ngl_steps(std::string_view text, std::string_view file,
                                      std::string_view station) {
  using namespace gnss_detail;
  const std::string_view want = trim(station);
  if (want.empty()) {
    throw InvalidArgument(
        "station: empty; expected the 4-character site name of the steps to "
        "read from '" +
        std::string(file) + "'");
  }
  std::vector<GnssStep> steps;
  bool any_line = false;
  Lines lines(text);
  std::string_view line;
  while (lines.next(line)) {
    const auto f = split_blanks(line);
    if (f.empty() || f[0].front() == '#') continue;
    any_line = true;
    if (!iequals(f[0], want)) continue;
    const std::size_t n = lines.number();
    if (f.size() < 3) {
      fail(file, n,
           std::to_string(f.size()) +
               " fields, expected at least 3 (SITE YYMMMDD code "
               "...)");
    }
    GnssStep s;
    try {
      s.mjd = ngl_date_to_mjd(f[1]);
    } catch (const InvalidArgument& e) {
      fail(file, n, std::string("column 2 (YYMMMDD): ") + e.what());
    }
    if (f[2] == "1" || f[2] == "2" || f[2] == "3") {
      s.code = f[2][0] - '0';
    } else {
      fail(file, n,
           "column 3 (code): " + detail::quote_text(f[2]) +
               " is not a step code; expected 1 (equipment change), 2 (earthquake) or 3 "
               "(other)");
    }
    s.earthquake = s.code == 2;
    if (s.earthquake) {
      if (f.size() < 7) {
        fail(file, n,
             std::to_string(f.size()) +
                 " fields, expected 7 for an earthquake (SITE "
                 "YYMMMDD 2 threshold distance magnitude event-id)");
      }
      static constexpr const char* names[] = {"threshold", "distance", "magnitude"};
      for (std::size_t i = 3; i < 6; ++i) finite_field(f, i, names[i - 3], file, n);
    }
    for (std::size_t i = 3; i < f.size(); ++i) {
      if (!s.description.empty()) s.description += ' ';
      s.description += f[i];
    }
    steps.push_back(std::move(s));
  }
  if (!any_line) {
    throw IoError(std::string(file) +
                  ": no step lines; expected lines 'SITE YYMMMDD code ...' (NGL steps file)");
  }
  std::stable_sort(steps.begin(), steps.end(),
                   [](const GnssStep& a, const GnssStep& b) { return a.mjd < b.mjd; });
  return steps;
}

std::vector<GnssStep> read_ngl_steps(const std::filesystem::path& path, std::string_view station) {
  const detail::Bytes bytes = detail::read_file_bytes(path);
  return parse_ngl_steps(bytes.view(), path.string(), station);
}

}  // namespace latent::io
