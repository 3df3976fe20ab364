#pragma once
// Uninitialised storage for large working arrays (a phase series of 10⁷ doubles, a file's bytes).
// Blocks of 2 MiB and more are 2 MiB-aligned and advised as transparent huge pages
// (madvise(MADV_HUGEPAGE); a no-op where the kernel does not offer them): first-touch page faults
// of a fresh 80 MB array cost more than the pass that fills it on a machine whose kernel only gives
// huge pages on request (/sys/kernel/mm/transparent_hugepage/enabled = madvise, the case here).
#include <cstddef>
#include <memory>
#include <span>

namespace latent {

struct FreeDeleter {
  void operator()(void* p) const noexcept;
};

// Advises [p, p + bytes) as transparent huge pages where it covers whole 2 MiB pages (for storage
// from another allocator, e.g. a std::vector after reserve() and before it is written). No-op
// below 2 MiB; advice only (errors ignored).
void advise_huge_pages(void* p, std::size_t bytes) noexcept;

// `bytes` of uninitialised storage, aligned to 64 bytes at least. Throws std::bad_alloc.
std::unique_ptr<unsigned char[], FreeDeleter> allocate_large(std::size_t bytes);

// A fixed-size array of doubles, not zero-filled.
class LargeBuffer {
 public:
  LargeBuffer() = default;
  explicit LargeBuffer(std::size_t n) : mem_(allocate_large(n * sizeof(double))), n_(n) {}
  double* data() { return reinterpret_cast<double*>(mem_.get()); }
  const double* data() const { return reinterpret_cast<const double*>(mem_.get()); }
  std::size_t size() const { return n_; }
  double& operator[](std::size_t i) { return data()[i]; }
  double operator[](std::size_t i) const { return data()[i]; }
  std::span<const double> span() const { return {data(), n_}; }

 private:
  std::unique_ptr<unsigned char[], FreeDeleter> mem_;
  std::size_t n_ = 0;
};

}  // namespace latent
