#pragma once
// Atomic output files: everything is written to `<path>.tmp-XXXXXX` in the same directory and
// renamed over `path` only when complete, so a reader never sees a partial file and a failure
// leaves nothing behind (docs/data.md "Atomic writes").
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <string_view>

namespace latent::io {

class AtomicFile {
 public:
  // Creates the temporary file; throws IoError (naming the path) if the directory is missing or
  // not writable.
  explicit AtomicFile(std::filesystem::path path);
  // Removes the temporary file unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  void write(std::string_view bytes) {
    out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  // Flushes, checks every write succeeded, syncs and renames onto the target. Throws IoError on
  // failure (the temporary is removed).
  void commit();

  const std::filesystem::path& path() const { return path_; }
  const std::filesystem::path& temp_path() const { return temp_; }

 private:
  void discard() noexcept;
  std::filesystem::path path_;
  std::filesystem::path temp_;
  std::ofstream out_;
  bool committed_ = false;
};

// Calls `write(stream)` and commits; if the callback throws, the temporary is removed and the
// exception propagates. E.g. `write_atomically(p, [&](std::ostream& os) { os << json.dump(2); });`
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& write);
void write_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace latent::io
