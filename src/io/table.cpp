#include "latent/io/table.hpp"

#include <algorithm>

#include "io/file_bytes.hpp"
#include "latent/core/error.hpp"

namespace latent::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

std::size_t Table::index_of(std::string_view name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i].name == name) return i;
  }
  throw InvalidArgument("column: '" + std::string(name) + "' not found in " +
                        (source.empty() ? std::string("table") : "'" + source + "'") +
                        "; available columns: " + detail::join_names(names()));
}

std::vector<std::string> Table::names() const {
  std::vector<std::string> n;
  n.reserve(columns.size());
  for (const auto& c : columns) n.push_back(c.name);
  return n;
}

void Table::add_column(std::string name, std::vector<double> values, std::string unit) {
  if (!columns.empty() && values.size() != rows()) {
    throw InvalidArgument("column '" + name + "': " + std::to_string(values.size()) +
                          " values, expected " + std::to_string(rows()) + " (the table's rows)");
  }
  columns.push_back(Column{std::move(name), std::move(unit), std::move(values)});
}

ColumnHeader parse_column_header(std::string_view field) {
  field = trim(field);
  for (const auto& [open, close] : {std::pair{'[', ']'}, std::pair{'(', ')'}}) {
    if (field.size() >= 3 && field.back() == close) {
      const auto pos = field.rfind(open);
      if (pos != std::string_view::npos && pos > 0) {
        const auto name = trim(field.substr(0, pos));
        const auto unit = trim(field.substr(pos + 1, field.size() - pos - 2));
        if (!name.empty()) return {std::string(name), std::string(unit)};
      }
    }
  }
  return {std::string(field), {}};
}

std::size_t resolve_column(std::string_view token, const std::vector<std::string>& names,
                           std::string_view source, std::string_view what) {
  token = trim(token);
  const auto where = [&] {
    return " in '" + std::string(source) + "'; available columns: " + detail::join_names(names) +
           " (or a 0-based index below " + std::to_string(names.size()) + ")";
  };
  std::size_t found = names.size();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == token) {
      if (found != names.size()) {
        throw InvalidArgument(std::string(what) + ": column name '" + std::string(token) +
                              "' is ambiguous (fields " + std::to_string(found + 1) + " and " +
                              std::to_string(i + 1) + ")" + where() + "; select it by index");
      }
      found = i;
    }
  }
  if (found != names.size()) return found;
  if (all_digits(token) && token.size() < 10) {
    const std::size_t idx = std::stoul(std::string(token));
    if (idx < names.size()) return idx;
    throw InvalidArgument(std::string(what) + ": column index " + std::string(token) +
                          " out of range" + where());
  }
  throw InvalidArgument(std::string(what) + ": unknown column '" + std::string(token) + "'" +
                        where());
}

std::vector<std::size_t> resolve_columns(std::string_view spec,
                                         const std::vector<std::string>& names,
                                         std::string_view source) {
  std::vector<std::size_t> out;
  if (trim(spec).empty()) {
    for (std::size_t i = 0; i < names.size(); ++i) out.push_back(i);
    return out;
  }
  std::size_t start = 0;
  while (start <= spec.size()) {
    auto end = spec.find(',', start);
    if (end == std::string_view::npos) end = spec.size();
    const auto token = trim(spec.substr(start, end - start));
    if (token.empty()) {
      throw InvalidArgument("columns: empty entry in '" + std::string(spec) +
                            "'; expected names or 0-based indices separated by commas");
    }
    out.push_back(resolve_column(token, names, source, "columns"));
    start = end + 1;
  }
  return out;
}

}  // namespace latent::io
