// GNSS series in CSV: a header, a time column (MJD) and one value column, read through parse_csv
// once the columns are chosen by name (docs/data.md "GNSS coordinate series").
#include <algorithm>
#include <optional>

#include "io/file_bytes.hpp"
#include "io/gnss_detail.hpp"
#include "latent/core/error.hpp"
#include "latent/io/csv.hpp"
#include "latent/io/gnss.hpp"

namespace latent::io::gnss_detail {
namespace {

// CSV: the header (first line that is not blank or a '#' comment) split as parse_csv splits it,
// so that the columns can be chosen by name before the rows are parsed.
struct CsvHeader {
  char delimiter = ',';
  std::vector<std::string> names;  // unit brackets removed, as parse_csv names the columns
  std::vector<std::string> raw;    // as written (quotes removed)
  std::vector<std::string> units;
  bool numeric = true;  // every field is a number: no header at all
};

std::optional<CsvHeader> read_csv_header(std::string_view text) {
  Lines lines(text);
  std::string_view line;
  while (lines.next(line)) {
    std::size_t hash = line.find('#');
    if (hash != std::string_view::npos &&
        line.substr(0, hash).find('"') == std::string_view::npos) {
      line = line.substr(0, hash);
    }
    if (trim(line).empty()) continue;
    CsvHeader h;
    bool quoted = false;
    std::size_t tabs = 0, semis = 0, commas = 0;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (quoted) continue;
      tabs += c == '\t';
      semis += c == ';';
      commas += c == ',';
    }
    h.delimiter = tabs ? '\t' : semis ? ';' : commas ? ',' : ' ';
    std::vector<std::string> fields;
    if (h.delimiter == ' ') {
      for (auto f : split_blanks(line)) fields.emplace_back(f);
    } else {
      std::string cur;
      quoted = false;
      for (char c : line) {
        if (c == '"') {
          quoted = !quoted;
          cur += c;
        } else if (c == h.delimiter && !quoted) {
          fields.push_back(cur);
          cur.clear();
        } else {
          cur += c;
        }
      }
      fields.push_back(cur);
    }
    for (auto& f : fields) {
      std::string_view v = trim(f);
      std::string name;
      if (v.size() >= 2 && v.front() == '"' && v.back() == '"') {
        v = v.substr(1, v.size() - 2);
        for (std::size_t i = 0; i < v.size(); ++i) {
          name += v[i];
          if (v[i] == '"' && i + 1 < v.size() && v[i + 1] == '"') ++i;
        }
      } else {
        name = std::string(v);
      }
      if (!to_number(trim(name)) && !trim(name).empty()) h.numeric = false;
      h.raw.push_back(name);
      auto ch = parse_column_header(name);
      h.names.push_back(std::move(ch.name));
      h.units.push_back(std::move(ch.unit));
    }
    return h;
  }
  return std::nullopt;
}

// The 1-based line of data row `row` (0-based) of a CSV: the lines after the header that are not
// blank or comments, as parse_csv counts them (only for messages).
std::size_t csv_row_line(std::string_view text, std::size_t row) {
  Lines lines(text);
  std::string_view line;
  std::size_t seen = 0;
  bool header = true;
  while (lines.next(line)) {
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos &&
        line.substr(0, hash).find('"') == std::string_view::npos) {
      line = line.substr(0, hash);
    }
    if (trim(line).empty()) continue;
    if (header) {
      header = false;
      continue;
    }
    if (seen++ == row) return lines.number();
  }
  return lines.number();
}

// The token parse_csv resolves back to column `i`: its name when that is unambiguous, else the
// index.
std::string column_token(const std::vector<std::string>& names, std::size_t i) {
  const std::string& name = names[i];
  const bool usable = !name.empty() && name.find(',') == std::string::npos && trim(name) == name &&
                      std::count(names.begin(), names.end(), name) == 1;
  return usable ? name : std::to_string(i);
}

// A column the caller named: as written in the header ("dN[mm]"), else as parse_csv names it
// ("dN") or by 0-based index.
std::size_t given_column(const CsvHeader& h, std::string_view token, std::string_view file,
                         std::string_view what) {
  const auto it = std::find(h.raw.begin(), h.raw.end(), trim(token));
  if (it != h.raw.end() && std::count(h.raw.begin(), h.raw.end(), *it) == 1) {
    return static_cast<std::size_t>(it - h.raw.begin());
  }
  return resolve_column(token, h.names, file, what);
}

}  // namespace

GnssSeries parse_gnss_csv(std::string_view text, std::string_view file, const GnssReadOptions& o) {
  const auto header = read_csv_header(text);
  if (!header) {
    throw IoError(std::string(file) + ": no data (only blank lines and comments)");
  }
  const auto& names = header->names;
  if (header->numeric) {
    throw IoError(std::string(file) +
                  ": the first line is numbers, not a header; expected a CSV header naming the "
                  "time column (mjd, time or t) and the value column");
  }
  std::size_t t = names.size();
  if (!o.time_column.empty()) {
    t = given_column(*header, o.time_column, file, "time_column");
  } else {
    for (const char* candidate : {"mjd", "time", "t"}) {
      for (std::size_t i = 0; i < names.size() && t == names.size(); ++i) {
        if (iequals(trim(names[i]), candidate)) t = i;
      }
    }
    if (t == names.size()) {
      throw IoError(std::string(file) +
                    ": no time column; expected a column named mjd, time or t (any case), or "
                    "give time_column; columns: " +
                    detail::join_names(names));
    }
  }
  std::size_t v = names.size();
  if (!o.value_column.empty()) {
    v = given_column(*header, o.value_column, file, "value_column");
    if (v == t) {
      throw InvalidArgument("value_column '" + o.value_column + "' is the time column of '" +
                            std::string(file) + "'; choose another column");
    }
  } else {
    std::vector<std::string> others;
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (i != t) {
        v = i;
        others.push_back(names[i]);
      }
    }
    if (others.empty()) {
      throw IoError(std::string(file) + ": only the time column '" + names[t] +
                    "'; expected a value column after it");
    }
    if (others.size() > 1) {
      throw InvalidArgument("value_column: '" + std::string(file) + "' has " +
                            std::to_string(others.size()) + " columns besides the time column '" +
                            names[t] + "' (" + detail::join_names(others) + "); choose one");
    }
  }
  CsvOptions csv;
  csv.delimiter = header->delimiter;
  csv.header = HeaderMode::present;
  csv.time_column = column_token(names, t);
  csv.columns = column_token(names, v);
  csv.require_finite = true;
  Table table = parse_csv(text, csv, file);
  GnssSeries s;
  s.mjd = std::move(table.time.values);
  s.value = std::move(table.columns.at(0).values);
  for (std::size_t i = 1; i < s.mjd.size(); ++i) {
    if (!(s.mjd[i] > s.mjd[i - 1])) {
      check_epoch_order(s.mjd[i - 1], csv_row_line(text, i - 1), s.mjd[i], csv_row_line(text, i),
                        file);
    }
  }
  s.component = names[v];
  if (!header->units[v].empty()) s.unit = header->units[v];
  s.station = stem_of(file);
  return s;
}

}  // namespace latent::io::gnss_detail
