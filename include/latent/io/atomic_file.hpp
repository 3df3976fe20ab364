#pragma once
// Output files that are never seen half-written (docs/data.md "Output files").
//  - A regular file (or a name that does not exist yet) is written to `<path>.tmp-XXXXXX` in the
//    same directory and renamed over `path` only when complete: a reader never sees a partial
//    file and a failure leaves nothing behind. A symbolic link is followed: its target is
//    replaced, the link stays.
//  - Anything else that exists (a FIFO, a terminal, a character device) cannot be replaced by a
//    rename without destroying it: it is opened and written through, every write and the close
//    are checked. A directory is an error. The name "-" is standard output, written through.
//  - While a temporary exists it is listed in a signal-safe table; with
//    install_interrupt_cleanup() a SIGINT/SIGTERM/SIGHUP/SIGQUIT removes every listed temporary
//    before the process dies of the signal.
#include <filesystem>
#include <functional>
#include <ostream>
#include <streambuf>
#include <string_view>
#include <vector>

namespace latent::io {

// An output stream buffer over a file descriptor that checks every write(2) (retrying EINTR and
// short writes) and remembers the first errno, so that a full disk or a closed pipe is reported
// with its cause instead of a silently short file.
class CheckedFdBuf : public std::streambuf {
 public:
  CheckedFdBuf() : buf_(1 << 16) { setp(buf_.data(), buf_.data() + buf_.size()); }
  void attach(int fd) { fd_ = fd; }
  int fd() const { return fd_; }
  int error() const { return error_; }  // first errno of a failed write, 0 if none
  // Flushes and closes; returns false (with error() set) if a write or the close failed.
  bool close();

 protected:
  int_type overflow(int_type ch) override;
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain();
  std::vector<char> buf_;
  int fd_ = -1;
  int error_ = 0;
};

class AtomicFile {
 public:
  // Creates the temporary file (or opens a special file for writing); throws IoError (naming the
  // path) if the directory is missing or not writable, or the path is a directory.
  explicit AtomicFile(std::filesystem::path path);
  // Removes the temporary file unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  void write(std::string_view bytes) {
    out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  // Flushes, checks every write succeeded, syncs and renames onto the target (or closes the
  // special file). Throws IoError on failure (the temporary is removed).
  void commit();

  const std::filesystem::path& path() const { return path_; }
  // Empty when the target is a special file written through.
  const std::filesystem::path& temp_path() const { return temp_; }

 private:
  void discard() noexcept;
  std::filesystem::path path_;    // as given, for messages
  std::filesystem::path target_;  // where the bytes end up (a link's target)
  std::filesystem::path temp_;
  CheckedFdBuf buf_;
  std::ostream out_{&buf_};
  int slot_ = -1;  // index in the signal-cleanup table, -1 if none
  bool committed_ = false;
};

// Calls `write(stream)` and commits; if the callback throws, the temporary is removed and the
// exception propagates. E.g. `write_atomically(p, [&](std::ostream& os) { os << json.dump(2); });`
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& write);
void write_atomically(const std::filesystem::path& path, std::string_view content);

// Installs handlers for SIGINT, SIGTERM, SIGHUP and SIGQUIT that remove every temporary of a live
// AtomicFile and then let the signal terminate the process as it would have (so the exit status
// still says which signal). For programs (the CLI), not for a library embedded elsewhere.
void install_interrupt_cleanup();

// True when both paths exist and are the same file (same device and inode; links followed).
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace latent::io
