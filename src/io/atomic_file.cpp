#include "latent/io/atomic_file.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "latent/core/error.hpp"

namespace latent::io {

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  if (path_.empty()) throw InvalidArgument("path: empty; expected an output file name");
  // mkstemp in the target's directory: the rename is then atomic (same file system) and the
  // temporary name is unique even when several writers target the same file.
  std::string templ = path_.string() + ".tmp-XXXXXX";
  const int fd = ::mkstemp(templ.data());
  if (fd < 0) {
    const int err = errno;
    throw IoError("cannot write '" + path_.string() + "': " + std::strerror(err) +
                  (err == ENOENT ? " (does the directory exist?)" : ""));
  }
  ::close(fd);
  temp_ = templ;
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    discard();
    throw IoError("cannot write '" + path_.string() + "': cannot open temporary '" +
                  temp_.string() + "'");
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) discard();
}

void AtomicFile::discard() noexcept {
  if (out_.is_open()) out_.close();
  if (!temp_.empty()) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  if (committed_) return;
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || out_.fail()) {
    discard();
    throw IoError("cannot write '" + path_.string() + "': write failed (disk full?)");
  }
  // fsync before rename, so that a crash cannot leave a renamed but empty file.
  const int fd = ::open(temp_.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  // mkstemp creates 0600; give the output the usual permissions (umask applies).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::chmod(temp_.c_str(), 0666 & ~mask);
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    discard();
    throw IoError("cannot write '" + path_.string() + "': rename failed: " + std::strerror(err));
  }
  committed_ = true;
}

void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& write) {
  AtomicFile file(path);
  write(file.stream());  // if this throws, ~AtomicFile removes the temporary
  file.commit();
}

void write_atomically(const std::filesystem::path& path, std::string_view content) {
  AtomicFile file(path);
  file.write(content);
  file.commit();
}

}  // namespace latent::io
