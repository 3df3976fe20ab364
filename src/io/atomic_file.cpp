#include "latent/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "latent/core/error.hpp"

namespace latent::io {
namespace {

// The signal-cleanup table: a fixed array, so that the handler touches no heap and no lock.
// A slot is 0 free, 1 reserved (mkstemp may have created the file), 2 live.
constexpr std::size_t kSlots = 64;
constexpr std::size_t kPathMax = 4096;
struct TempSlot {
  std::atomic<int> state{0};
  char path[kPathMax];
};
std::array<TempSlot, kSlots> g_slots;

int reserve_slot(const std::string& templ) {
  if (templ.size() + 1 > kPathMax) return -1;
  for (std::size_t i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_slots[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_slots[i].path, templ.c_str(), templ.size() + 1);
      return static_cast<int>(i);
    }
  }
  return -1;
}

void release_slot(int slot) {
  if (slot >= 0) g_slots[static_cast<std::size_t>(slot)].state.store(0);
}

extern "C" void remove_temporaries_and_die(int sig) {
  // Async-signal-safe: atomics, unlink, signal, raise.
  for (auto& s : g_slots) {
    if (s.state.load() != 0) ::unlink(s.path);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

std::string cannot_write(const std::filesystem::path& p, const std::string& why) {
  return "cannot write '" + p.string() + "': " + why;
}

}  // namespace

bool CheckedFdBuf::drain() {
  const char* p = pbase();
  std::size_t left = static_cast<std::size_t>(pptr() - pbase());
  while (left > 0 && error_ == 0) {
    const ssize_t w = ::write(fd_, p, left);
    if (w < 0) {
      if (errno == EINTR) continue;
      error_ = errno;
    } else if (w == 0) {
      error_ = EIO;
    } else {
      p += w;
      left -= static_cast<std::size_t>(w);
    }
  }
  setp(buf_.data(), buf_.data() + buf_.size());
  return error_ == 0;
}

CheckedFdBuf::int_type CheckedFdBuf::overflow(int_type ch) {
  if (!drain()) return traits_type::eof();
  if (!traits_type::eq_int_type(ch, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(ch);
    pbump(1);
  }
  return traits_type::not_eof(ch);
}

bool CheckedFdBuf::close() {
  if (fd_ < 0) return error_ == 0;
  drain();
  if (::close(fd_) != 0 && error_ == 0) error_ = errno;
  fd_ = -1;
  return error_ == 0;
}

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  struct stat sa {};
  struct stat sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

void install_interrupt_cleanup() {
  struct sigaction sa {};
  sa.sa_handler = remove_temporaries_and_die;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
    struct sigaction old {};
    // Keep an inherited "ignore" (e.g. nohup): the process is then not meant to die of it.
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    ::sigaction(sig, &sa, nullptr);
  }
}

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  if (path_.empty()) throw InvalidArgument("path: empty; expected an output file name");
  target_ = path_;
  if (path_ == "-") {  // standard output: written through a duplicate of descriptor 1
    std::fflush(stdout);
    const int fd = ::dup(STDOUT_FILENO);
    if (fd < 0) throw IoError(cannot_write(path_, std::strerror(errno)));
    buf_.attach(fd);
    return;
  }
  std::error_code ec;
  const auto link = std::filesystem::symlink_status(path_, ec);
  if (!ec && std::filesystem::is_symlink(link)) {
    const auto resolved = std::filesystem::weakly_canonical(path_, ec);
    if (!ec) target_ = resolved;
  }
  struct stat st {};
  if (::stat(target_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    if (S_ISDIR(st.st_mode)) throw IoError(cannot_write(path_, "it is a directory"));
    // A FIFO, terminal or device: renaming over it would destroy it; write through it instead.
    const int fd = ::open(target_.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) throw IoError(cannot_write(path_, std::strerror(errno)));
    buf_.attach(fd);
    return;
  }
  // mkstemp in the target's directory: the rename is then atomic (same file system) and the
  // temporary name is unique even when several writers target the same file.
  std::string templ = target_.string() + ".tmp-XXXXXX";
  slot_ = reserve_slot(templ);
  char* name = slot_ >= 0 ? g_slots[static_cast<std::size_t>(slot_)].path : templ.data();
  const int fd = ::mkstemp(name);
  if (fd < 0) {
    const int err = errno;
    release_slot(slot_);
    slot_ = -1;
    throw IoError(cannot_write(path_, std::string(std::strerror(err)) +
                                          (err == ENOENT ? " (does the directory exist?)" : "")));
  }
  temp_ = name;
  if (slot_ >= 0) g_slots[static_cast<std::size_t>(slot_)].state.store(2);
  buf_.attach(fd);
}

AtomicFile::~AtomicFile() {
  if (!committed_) discard();
}

void AtomicFile::discard() noexcept {
  buf_.close();
  if (!temp_.empty()) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
  release_slot(slot_);
  slot_ = -1;
}

void AtomicFile::commit() {
  if (committed_) return;
  out_.flush();
  // fsync before rename, so that a crash cannot leave a renamed but empty file.
  if (!temp_.empty() && buf_.error() == 0) ::fsync(buf_.fd());
  if (!buf_.close() || !out_) {
    const int err = buf_.error();
    discard();
    throw IoError(cannot_write(path_, std::string("write failed: ") +
                                          (err != 0 ? std::strerror(err) : "I/O error") +
                                          (err == ENOSPC ? " (disk full)" : "")));
  }
  if (temp_.empty()) {  // written through a special file: nothing to rename
    committed_ = true;
    return;
  }
  // mkstemp creates 0600; give the output the usual permissions (umask applies).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::chmod(temp_.c_str(), 0666 & ~mask);
  if (std::rename(temp_.c_str(), target_.c_str()) != 0) {
    const int rename_err = errno;
    discard();
    throw IoError(cannot_write(path_, std::string("rename failed: ") + std::strerror(rename_err)));
  }
  release_slot(slot_);
  slot_ = -1;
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
