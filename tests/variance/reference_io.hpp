#pragma once
// Test-only readers for ../shared/data (gzip or plain text via zlib, which reads both): numeric
// columns, Stable32 result tables. Independent of the io module on purpose (a second reader).
#include <zlib.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace latent::testing {

inline std::vector<std::string> read_lines(const std::filesystem::path& path) {
  gzFile f = gzopen(path.string().c_str(), "rb");
  if (f == nullptr) throw std::runtime_error("cannot open " + path.string());
  std::vector<std::string> lines;
  std::string cur;
  char buf[1 << 16];
  int got = 0;
  while ((got = gzread(f, buf, sizeof buf)) > 0) {
    for (int i = 0; i < got; ++i) {
      if (buf[i] == '\n') {
        if (!cur.empty() && cur.back() == '\r') cur.pop_back();
        lines.push_back(cur);
        cur.clear();
      } else {
        cur.push_back(buf[i]);
      }
    }
  }
  gzclose(f);
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

// Column `col` (0-based) of a comma-separated table with `header_lines` header lines; lines
// starting with '#' and empty lines are skipped.
inline std::vector<double> read_column(const std::filesystem::path& path, int col = 0,
                                       int header_lines = 0) {
  std::vector<double> out;
  int skipped = 0;
  for (const auto& line : read_lines(path)) {
    if (line.empty() || line[0] == '#') continue;
    if (skipped < header_lines) {
      ++skipped;
      continue;
    }
    const char* p = line.c_str();
    for (int c = 0; c < col; ++c) {
      p = std::strchr(p, ',');
      if (p == nullptr) throw std::runtime_error("missing column in " + path.string());
      ++p;
    }
    out.push_back(std::strtod(p, nullptr));
  }
  return out;
}

// The first `ncols` comma-separated columns, in one pass over the file.
inline std::vector<std::vector<double>> read_columns(const std::filesystem::path& path, int ncols,
                                                     int header_lines = 0) {
  std::vector<std::vector<double>> out(ncols);
  int skipped = 0;
  for (const auto& line : read_lines(path)) {
    if (line.empty() || line[0] == '#') continue;
    if (skipped < header_lines) {
      ++skipped;
      continue;
    }
    const char* p = line.c_str();
    for (int c = 0; c < ncols; ++c) {
      char* end = nullptr;
      out[c].push_back(std::strtod(p, &end));
      p = end;
      if (*p == ',') ++p;
    }
  }
  return out;
}

struct Stable32Row {
  long long af = 0;
  double tau = 0;
  long long n = 0;
  int alpha = 0;
  double min_sigma = 0, sigma = 0, max_sigma = 0;
};

// 7-column rows (AF Tau # Alpha MinSigma Sigma MaxSigma), or the 4 columns of MTIE and TIE rms
// tables (AF Tau # value; alpha and bounds 0). n is read as a number: Theo1 tables print it in
// floating point with 5 significant digits.
inline std::vector<Stable32Row> read_stable32(const std::filesystem::path& path) {
  std::vector<Stable32Row> rows;
  for (const auto& line : read_lines(path)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::vector<double> v;
    for (double d; in >> d;) v.push_back(d);
    Stable32Row r;
    if (v.size() == 7) {
      r.alpha = static_cast<int>(v[3]);
      r.min_sigma = v[4];
      r.sigma = v[5];
      r.max_sigma = v[6];
    } else if (v.size() == 4) {
      r.sigma = v[3];
    } else {
      continue;
    }
    r.af = std::llround(v[0]);
    r.tau = v[1];
    r.n = std::llround(v[2]);
    rows.push_back(r);
  }
  return rows;
}

// One entry of stable32/manifest.json.
struct Stable32Case {
  std::string result_file, data, data_type, statistic;
  double tau0 = 1;
  bool has_ci = false;
  double ci_tol = 1e-3;  // tolerance_ci_rel when the manifest gives one
};

// The manifest's entries whose statistic `keep` accepts.
template <class Keep>
std::vector<Stable32Case> stable32_cases(const std::filesystem::path& dir, const Keep& keep) {
  std::ifstream in(dir / "manifest.json");
  const auto j = nlohmann::json::parse(in);
  std::vector<Stable32Case> out;
  for (const auto& f : j.at("files")) {
    Stable32Case c{f.at("result_file"),
                   f.at("data"),
                   f.at("data_type"),
                   f.at("statistic"),
                   f.at("tau0_s").get<double>(),
                   f.at("has_ci").get<bool>()};
    if (f.contains("tolerance_ci_rel") && f.at("tolerance_ci_rel").is_number())
      c.ci_tol = f.at("tolerance_ci_rel").get<double>();
    if (keep(c.statistic)) out.push_back(c);
  }
  return out;
}

}  // namespace latent::testing
