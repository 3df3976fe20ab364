#pragma once
// Whole-file reading for the io parsers (internal).
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "latent/core/large_buffer.hpp"

namespace latent::io::detail {

// A byte buffer that is not zero-filled on allocation (a 40 MB memset costs as much as parsing
// the numbers), grown by copying only when a gzip stream outgrows its stated size.
class Bytes {
 public:
  Bytes() = default;
  explicit Bytes(std::size_t capacity) { reserve(capacity); }
  void reserve(std::size_t capacity);  // keeps the content
  char* data() { return reinterpret_cast<char*>(buf_.get()); }
  const char* data() const { return reinterpret_cast<const char*>(buf_.get()); }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return cap_; }
  void set_size(std::size_t n) { size_ = n; }
  std::string_view view() const { return {data(), size_}; }

 private:
  std::unique_ptr<unsigned char[], FreeDeleter> buf_;  // allocate_large: huge pages when large
  std::size_t size_ = 0;
  std::size_t cap_ = 0;
};

// The bytes of `path`, decompressed when they start with the gzip magic (0x1f 0x8b). Throws
// IoError naming the file on any failure (missing, unreadable, corrupt or truncated gzip).
Bytes read_file_bytes(const std::filesystem::path& path);

// "a, b, c" for messages listing the available columns.
std::string join_names(const std::vector<std::string>& names);

// Printable excerpt of a field for an error message (control bytes escaped, long text cut).
std::string quote_text(std::string_view text);

}  // namespace latent::io::detail
