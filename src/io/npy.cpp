// NumPy format: https://numpy.org/doc/stable/reference/generated/numpy.lib.format.html
// magic "\x93NUMPY", major, minor, header length (uint16 LE for v1, uint32 LE for v2/v3), then a
// Python dict literal {'descr': ..., 'fortran_order': ..., 'shape': (...), } padded to 64 bytes.
#include "latent/io/npy.hpp"

#include <bit>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>

#include "io/file_bytes.hpp"
#include "io/npy_layout.hpp"
#include "latent/core/error.hpp"
#include "latent/core/large_buffer.hpp"
#include "latent/core/message.hpp"
#include "latent/io/atomic_file.hpp"

namespace latent::io {
namespace {

static_assert(std::endian::native == std::endian::little,
              "npy/raw code assumes a little-endian host");

struct NpyHeader {
  char endian = '<';
  char kind = 'f';
  std::size_t item = 8;
  bool fortran = false;
  std::vector<std::size_t> shape;
};

[[noreturn]] void bad(std::string_view source, const std::string& what) {
  throw IoError(std::string(source) + ": not a valid .npy file: " + what);
}

class DictScanner {
 public:
  DictScanner(std::string_view text, std::string_view source) : s_(text), source_(source) {}

  // Finds `'key':` and leaves the cursor on the value.
  bool seek_key(std::string_view key) {
    for (char q : {'\'', '"'}) {
      const std::string k = std::string(1, q) + std::string(key) + q;
      const auto pos = s_.find(k);
      if (pos == std::string_view::npos) continue;
      i_ = pos + k.size();
      skip_ws();
      if (i_ >= s_.size() || s_[i_] != ':') bad(source_, "no ':' after key " + k);
      ++i_;
      skip_ws();
      return true;
    }
    return false;
  }
  std::string string_value() {
    if (i_ >= s_.size() || (s_[i_] != '\'' && s_[i_] != '"')) bad(source_, "descr is not a string");
    const char q = s_[i_++];
    const auto end = s_.find(q, i_);
    if (end == std::string_view::npos) bad(source_, "unterminated string in header");
    std::string v(s_.substr(i_, end - i_));
    i_ = end + 1;
    return v;
  }
  bool bool_value() {
    if (s_.substr(i_, 4) == "True") return true;
    if (s_.substr(i_, 5) == "False") return false;
    bad(source_, "fortran_order is neither True nor False");
  }
  std::vector<std::size_t> tuple_value() {
    if (i_ >= s_.size() || s_[i_] != '(') bad(source_, "shape is not a tuple");
    ++i_;
    std::vector<std::size_t> dims;
    for (;;) {
      skip_ws();
      if (i_ < s_.size() && s_[i_] == ')') break;
      if (i_ < s_.size() && s_[i_] == '-') bad(source_, "shape has a negative dimension");
      std::size_t v = 0;
      std::size_t digits = 0;
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) {
        if (++digits > 15) bad(source_, "shape dimension too large");
        v = v * 10 + static_cast<std::size_t>(s_[i_++] - '0');
      }
      if (digits == 0) bad(source_, "shape holds a non-integer");
      dims.push_back(v);
      skip_ws();
      if (i_ < s_.size() && s_[i_] == ',') {
        ++i_;
        continue;
      }
      if (i_ < s_.size() && s_[i_] == ')') break;
      bad(source_, "malformed shape tuple");
    }
    return dims;
  }

 private:
  void skip_ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n')) ++i_;
  }
  std::string_view s_;
  std::string_view source_;
  std::size_t i_ = 0;
};

NpyHeader parse_header(std::string_view dict, std::string_view source) {
  NpyHeader h;
  DictScanner sc(dict, source);
  if (!sc.seek_key("descr")) bad(source, "header has no 'descr'");
  const std::string descr = sc.string_value();
  const bool ok_form = descr.size() == 3 &&
                       (descr[0] == '<' || descr[0] == '>' || descr[0] == '=') &&
                       (descr[1] == 'f' || descr[1] == 'i') && (descr[2] == '4' || descr[2] == '8');
  if (!ok_form) {
    throw IoError(std::string(source) + ": .npy dtype '" + truncate_for_message(descr) +
                  "' is not supported; expected '<f8', '<f4', '>f8', '>f4', '<i4' or '<i8'");
  }
  h.endian = descr[0] == '=' ? '<' : descr[0];
  h.kind = descr[1];
  h.item = static_cast<std::size_t>(descr[2] - '0');
  if (!sc.seek_key("fortran_order")) bad(source, "header has no 'fortran_order'");
  h.fortran = sc.bool_value();
  if (!sc.seek_key("shape")) bad(source, "header has no 'shape'");
  h.shape = sc.tuple_value();
  return h;
}

template <typename T>
T load(const char* p, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

double load_value(const char* p, const NpyHeader& h) {
  const bool swap = h.endian == '>';
  if (h.kind == 'f') {
    return h.item == 8 ? load<double>(p, swap) : static_cast<double>(load<float>(p, swap));
  }
  return h.item == 8 ? static_cast<double>(load<std::int64_t>(p, swap))
                     : static_cast<double>(load<std::int32_t>(p, swap));
}

// Shape tuple text "(rows, cols)" or "(rows,)"; built by appends (GCC 12 raises a false
// -Wrestrict on chained operator+ here).
std::string shape_text(std::size_t rows, std::size_t cols, bool two_d) {
  std::string s = "(";
  s += std::to_string(rows);
  s += ',';
  if (two_d) {
    s += ' ';
    s += std::to_string(cols);
  }
  s += ')';
  return s;
}

std::string header_text(NpyDtype dtype, const std::string& shape, bool& v2) {
  std::string dict = std::string("{'descr': '") + (dtype == NpyDtype::f8 ? "<f8" : "<f4") +
                     "', 'fortran_order': False, 'shape': " + shape + ", }";
  // Total of magic (6) + version (2) + length (2 or 4) + dict + padding + '\n' is a multiple of 64.
  v2 = dict.size() + 1 + 10 > 65535;
  const std::size_t prefix = v2 ? 12 : 10;
  const std::size_t total = (prefix + dict.size() + 1 + 63) / 64 * 64;
  dict.append(total - prefix - dict.size() - 1, ' ');
  dict += '\n';
  std::string out = "\x93NUMPY";
  out += static_cast<char>(v2 ? 2 : 1);
  out += '\0';
  const std::size_t len = dict.size();
  for (std::size_t i = 0; i < (v2 ? 4u : 2u); ++i)
    out += static_cast<char>((len >> (8 * i)) & 0xff);
  return out + dict;
}

void write_values(AtomicFile& file, const std::vector<const std::vector<double>*>& cols,
                  std::size_t rows, NpyDtype dtype) {
  std::string buf;
  constexpr std::size_t flush_at = 1u << 20;
  for (std::size_t i = 0; i < rows; ++i) {
    for (const auto* c : cols) {
      const double v = (*c)[i];
      if (dtype == NpyDtype::f8) {
        buf.append(reinterpret_cast<const char*>(&v), 8);
      } else {
        const float f = static_cast<float>(v);
        buf.append(reinterpret_cast<const char*>(&f), 4);
      }
    }
    if (buf.size() >= flush_at) {
      file.write(buf);
      buf.clear();
    }
  }
  file.write(buf);
}

}  // namespace

Table parse_npy(std::string_view bytes, std::string_view source) {
  if (bytes.size() < 10 || bytes.substr(0, 6) != std::string_view("\x93NUMPY", 6)) {
    bad(source, "missing the magic bytes \\x93NUMPY");
  }
  const int major = static_cast<unsigned char>(bytes[6]);
  if (major < 1 || major > 3) bad(source, "format version " + std::to_string(major) + " unknown");
  std::size_t header_len = 0;
  std::size_t offset = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(bytes[8]) |
                 (static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    offset = 10;
  } else {
    if (bytes.size() < 12) bad(source, "truncated header");
    for (int i = 0; i < 4; ++i) {
      header_len |= static_cast<std::size_t>(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
    }
    offset = 12;
  }
  if (header_len > bytes.size() - offset) bad(source, "header longer than the file");
  const NpyHeader h = parse_header(bytes.substr(offset, header_len), source);
  offset += header_len;
  if (h.shape.empty() || h.shape.size() > 2) {
    throw IoError(std::string(source) + ": .npy array has " + std::to_string(h.shape.size()) +
                  " dimensions; expected a 1-D or 2-D array");
  }
  const std::size_t rows = h.shape[0];
  const std::size_t cols = h.shape.size() == 2 ? h.shape[1] : 1;
  if (rows == 0 || cols == 0) throw IoError(std::string(source) + ": .npy array is empty");
  const std::size_t data = bytes.size() - offset;
  if (rows > data / h.item / cols || rows * cols * h.item != data) {
    throw IoError(std::string(source) + ": .npy data holds " + std::to_string(data) +
                  " bytes, expected " + std::to_string(rows) + " x " + std::to_string(cols) +
                  " x " + std::to_string(h.item) + " (truncated or corrupt)");
  }
  Table t;
  t.source = std::string(source);
  const char* p = bytes.data() + offset;
  for (std::size_t j = 0; j < cols; ++j) {
    std::vector<double> v;
    v.reserve(rows);
    advise_huge_pages(v.data(), rows * sizeof(double));  // before the first write touches it
    v.resize(rows);
    for (std::size_t i = 0; i < rows; ++i) {
      // C order: element (i, j) at i·cols + j; Fortran order: at j·rows + i.
      const std::size_t idx = h.fortran ? j * rows + i : i * cols + j;
      v[i] = load_value(p + idx * h.item, h);
    }
    t.columns.push_back(Column{std::to_string(j), {}, std::move(v)});
  }
  return t;
}

std::optional<detail::NpyLayout> detail::npy_f8_single_column(std::string_view head,
                                                              std::size_t size) {
  if (head.size() > size || head.size() < 12 ||
      head.substr(0, 6) != std::string_view("\x93NUMPY", 6))
    return std::nullopt;
  const int major = static_cast<unsigned char>(head[6]);
  if (major < 1 || major > 3) return std::nullopt;
  std::size_t header_len = 0, offset = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(head[8]) |
                 (static_cast<std::size_t>(static_cast<unsigned char>(head[9])) << 8);
    offset = 10;
  } else {
    for (int i = 0; i < 4; ++i)
      header_len |= static_cast<std::size_t>(static_cast<unsigned char>(head[8 + i])) << (8 * i);
    offset = 12;
  }
  if (header_len > head.size() - offset) return std::nullopt;  // not all in `head`, or truncated
  NpyHeader h;
  try {
    h = parse_header(head.substr(offset, header_len), "npy");
  } catch (const IoError&) {
    return std::nullopt;
  }
  offset += header_len;
  if (h.endian != '<' || h.kind != 'f' || h.item != 8) return std::nullopt;
  const bool one_column = h.shape.size() == 1 || (h.shape.size() == 2 && h.shape[1] == 1);
  if (!one_column || h.shape[0] == 0) return std::nullopt;
  if (h.shape[0] > (size - offset) / 8 || h.shape[0] * 8 != size - offset) return std::nullopt;
  return detail::NpyLayout{offset, h.shape[0]};
}

Table read_npy(const std::filesystem::path& path) {
  const detail::Bytes bytes = detail::read_file_bytes(path);
  return parse_npy(bytes.view(), path.string());
}

void write_npy(const std::filesystem::path& path, const Table& table, NpyDtype dtype) {
  if (table.columns.empty())
    throw InvalidArgument("table: no columns to write to '" + path.string() + "'");
  std::vector<const std::vector<double>*> cols;
  const std::size_t rows = table.columns[0].values.size();
  for (const auto& c : table.columns) {
    if (c.values.size() != rows) {
      throw InvalidArgument("table: column '" + c.name + "' has " +
                            std::to_string(c.values.size()) + " values, expected " +
                            std::to_string(rows));
    }
    cols.push_back(&c.values);
  }
  bool v2 = false;
  const std::string head = header_text(dtype, shape_text(rows, cols.size(), true), v2);
  AtomicFile file(path);
  file.write(head);
  write_values(file, cols, rows, dtype);
  file.commit();
}

void write_npy(const std::filesystem::path& path, std::span<const double> values, NpyDtype dtype) {
  bool v2 = false;
  const std::string head = header_text(dtype, shape_text(values.size(), 0, false), v2);
  const std::vector<double> copy(values.begin(), values.end());
  AtomicFile file(path);
  file.write(head);
  write_values(file, {&copy}, copy.size(), dtype);
  file.commit();
}

}  // namespace latent::io
