#include <charconv>
#include <cmath>
#include <string>

#include "latent/core/error.hpp"
#include "latent/io/atomic_file.hpp"
#include "latent/io/csv.hpp"

namespace latent::io {
namespace {

void append_double(std::string& out, double v) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  char buf[32];
  // Shortest representation that parses back to the same double (round trip).
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

std::string header_field(const Column& c, bool units, char delim) {
  std::string s = c.name;
  if (units && !c.unit.empty()) s += "[" + c.unit + "]";
  // Quote when the name would otherwise break the line apart or look like a comment.
  const bool needs_quotes =
      s.empty() || s.find_first_of(std::string("\"#\r\n") + delim) != std::string::npos;
  if (!needs_quotes) return s;
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"') q += '"';
    q += ch;
  }
  return q + "\"";
}

}  // namespace

void write_csv(const std::filesystem::path& path, const Table& table,
               const CsvWriteOptions& options) {
  const char d = options.delimiter;
  if (!(d == ',' || d == ';' || d == '\t' || d == ' ' || d == '|')) {
    throw InvalidArgument("delimiter: '" + std::string(1, d) +
                          "' is not supported; expected ',', ';', tab, ' ' or '|'");
  }
  std::vector<const Column*> cols;
  if (table.has_time()) cols.push_back(&table.time);
  for (const auto& c : table.columns) cols.push_back(&c);
  if (cols.empty()) throw InvalidArgument("table: no columns to write to '" + path.string() + "'");
  const std::size_t rows = cols.front()->values.size();
  for (const auto* c : cols) {
    if (c->values.size() != rows) {
      throw InvalidArgument("table: column '" + c->name + "' has " +
                            std::to_string(c->values.size()) + " values, expected " +
                            std::to_string(rows));
    }
  }
  AtomicFile file(path);
  std::string buf;
  if (options.header) {
    for (std::size_t j = 0; j < cols.size(); ++j) {
      if (j) buf += d;
      buf += header_field(*cols[j], options.units, d);
    }
    buf += '\n';
  }
  constexpr std::size_t flush_at = 1u << 20;
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t j = 0; j < cols.size(); ++j) {
      if (j) buf += d;
      append_double(buf, cols[j]->values[i]);
    }
    buf += '\n';
    if (buf.size() >= flush_at) {
      file.write(buf);
      buf.clear();
    }
  }
  file.write(buf);
  file.commit();
}

}  // namespace latent::io
