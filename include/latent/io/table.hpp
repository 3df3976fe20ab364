#pragma once
// A table of named double columns, as read from a recording (docs/data.md).
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace latent::io {

// One named column of samples with its unit (empty = unknown).
struct Column {
  std::string name;
  std::string unit;  // from the header, e.g. "deg/s" for `gyro_x[deg/s]`; empty = not stated
  std::vector<double> values;
};

// Column-major table. Every column has the same length. The time column, when one was asked for,
// is kept apart from the data columns (it is not a signal).
struct Table {
  std::vector<Column> columns;  // data columns, in the order they were selected
  Column time;                  // empty values when no time column was read
  std::string source;           // file name (or source name) the table came from

  std::size_t rows() const {
    return columns.empty() ? time.values.size() : columns[0].values.size();
  }
  std::size_t cols() const { return columns.size(); }
  bool has_time() const { return !time.values.empty(); }

  // Index of the column called `name`; throws InvalidArgument listing the available names.
  std::size_t index_of(std::string_view name) const;
  const Column& column(std::string_view name) const { return columns[index_of(name)]; }
  std::vector<std::string> names() const;

  // Appends a column; throws InvalidArgument if its length differs from rows() (non-empty table).
  void add_column(std::string name, std::vector<double> values, std::string unit = {});
};

// Splits a header field into name and unit: `gyro_x[deg/s]`, `gyro_x [deg/s]` and
// `gyro_x (rad/s)` all give {"gyro_x", unit}; a field without brackets is all name.
struct ColumnHeader {
  std::string name;
  std::string unit;
};
ColumnHeader parse_column_header(std::string_view field);

// Resolves a column selection such as "gyro_x,gyro_y" or "0,2" against `names`. A token that equals
// a name selects it (a duplicated name is an error); otherwise a token made of digits is a 0-based
// index. An empty spec selects every column. Throws InvalidArgument naming the token, `source`
// and listing the available columns.
std::vector<std::size_t> resolve_columns(std::string_view spec,
                                         const std::vector<std::string>& names,
                                         std::string_view source);
// Same for one column (e.g. the time column).
std::size_t resolve_column(std::string_view token, const std::vector<std::string>& names,
                           std::string_view source, std::string_view what);

}  // namespace latent::io
