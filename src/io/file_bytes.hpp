#pragma once
// Whole-file reading for the io parsers (internal).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace latent::io::detail {

// The bytes of `path`, decompressed when they start with the gzip magic (0x1f 0x8b). Throws
// IoError naming the file on any failure (missing, unreadable, corrupt or truncated gzip).
std::string read_file_bytes(const std::filesystem::path& path);

// "a, b, c" for messages listing the available columns.
std::string join_names(const std::vector<std::string>& names);

// Printable excerpt of a field for an error message (control bytes escaped, long text cut).
std::string quote_text(std::string_view text);

}  // namespace latent::io::detail
