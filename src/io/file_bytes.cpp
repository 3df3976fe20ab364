#include "io/file_bytes.hpp"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <vector>

#include "latent/core/error.hpp"

namespace latent::io::detail {
namespace {

Bytes gunzip_file(const std::filesystem::path& path, std::size_t size_hint) {
  gzFile gz = gzopen(path.c_str(), "rb");
  if (gz == nullptr) {
    throw IoError("cannot open '" + path.string() + "': " + std::strerror(errno));
  }
  gzbuffer(gz, 1u << 20);
  // Decompress straight into the final buffer, sized from ISIZE: no regrowth copies, and only
  // one more read to see the end of the stream (files > 4 GiB or concatenated members grow it).
  Bytes out(size_hint);
  std::size_t used = 0;
  for (;;) {
    if (used == out.capacity()) {
      out.reserve(out.capacity() + std::max<std::size_t>(out.capacity() / 2, 1u << 20));
    }
    constexpr std::size_t max_read = 1u << 30;  // gzread takes an unsigned count
    const std::size_t want = std::min(out.capacity() - used, max_read);
    const int n = gzread(gz, out.data() + used, static_cast<unsigned>(want));
    if (n < 0) {
      int code = 0;
      const std::string msg = gzerror(gz, &code);
      gzclose(gz);
      throw IoError("cannot decompress '" + path.string() + "': " + msg);
    }
    if (n == 0) break;
    used += static_cast<std::size_t>(n);
  }
  out.set_size(used);
  // gzread reports a truncated stream only through gzerror at end of file.
  int code = Z_OK;
  const char* msg = gzerror(gz, &code);
  if (code != Z_OK && code != Z_STREAM_END) {
    const std::string m = msg;
    gzclose(gz);
    throw IoError("cannot decompress '" + path.string() + "': " + m);
  }
  const int rc = gzclose(gz);
  if (rc != Z_OK) {
    throw IoError(
        "cannot decompress '" + path.string() +
        "': " + (rc == Z_BUF_ERROR ? "truncated gzip stream" : "gzip error " + std::to_string(rc)));
  }
  return out;
}

}  // namespace

void Bytes::reserve(std::size_t capacity) {
  if (capacity <= cap_) return;
  auto next = allocate_large(capacity);  // uninitialised: no page touched yet
  if (size_ > 0) std::memcpy(next.get(), buf_.get(), size_);
  buf_ = std::move(next);
  cap_ = capacity;
}

Bytes read_file_bytes(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw IoError("cannot read '" + path.string() + "': it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open '" + path.string() + "': " + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw IoError("cannot read '" + path.string() + "'");
  in.seekg(0, std::ios::beg);
  unsigned char magic[2] = {0, 0};
  if (size >= 2) in.read(reinterpret_cast<char*>(magic), 2);
  if (size >= 18 && magic[0] == 0x1f && magic[1] == 0x8b) {
    // ISIZE (last 4 bytes, little-endian) is the uncompressed size mod 2^32: a reserve hint.
    unsigned char isize[4];
    in.seekg(size - 4, std::ios::beg);
    in.read(reinterpret_cast<char*>(isize), 4);
    const std::size_t hint =
        static_cast<std::size_t>(isize[0]) | (static_cast<std::size_t>(isize[1]) << 8) |
        (static_cast<std::size_t>(isize[2]) << 16) | (static_cast<std::size_t>(isize[3]) << 24);
    in.close();
    // ISIZE comes from the file: cap it by deflate's maximum ratio (~1032:1) so that a corrupt
    // trailer cannot ask for gigabytes.
    const std::size_t cap = static_cast<std::size_t>(size) * 1032 + (1u << 16);
    return gunzip_file(path, std::min(hint, cap) + 1);
  }
  Bytes out(static_cast<std::size_t>(size) + 1);
  in.seekg(0, std::ios::beg);
  in.read(out.data(), size);
  if (in.gcount() != size) throw IoError("cannot read '" + path.string() + "': short read");
  out.set_size(static_cast<std::size_t>(size));
  return out;
}

std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) s += ", ";
    s += names[i].empty() ? "\"\"" : names[i];
  }
  return s;
}

std::string quote_text(std::string_view text) {
  constexpr std::size_t max_len = 40;
  std::string s = "\"";
  for (std::size_t i = 0; i < text.size() && i < max_len; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      s += buf;
    } else {
      s += static_cast<char>(c);
    }
  }
  if (text.size() > max_len) s += "...";
  s += '"';
  return s;
}

}  // namespace latent::io::detail
