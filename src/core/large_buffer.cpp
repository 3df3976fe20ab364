#include "latent/core/large_buffer.hpp"

#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <new>

namespace latent {

void FreeDeleter::operator()(void* p) const noexcept { std::free(p); }

void advise_huge_pages(void* p, std::size_t bytes) noexcept {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t lo = (a + kHuge - 1) / kHuge * kHuge, hi = (a + bytes) / kHuge * kHuge;
  if (hi > lo) (void)madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
}

std::unique_ptr<unsigned char[], FreeDeleter> allocate_large(std::size_t bytes) {
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  const std::size_t n = bytes == 0 ? 1 : bytes;
  void* p = nullptr;
  if (n >= kHuge) {
    const std::size_t rounded = (n + kHuge - 1) / kHuge * kHuge;  // aligned_alloc's contract
    p = std::aligned_alloc(kHuge, rounded);
    if (p) (void)madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failure changes nothing
  } else {
    p = std::aligned_alloc(64, (n + 63) / 64 * 64);
  }
  if (!p) throw std::bad_alloc();
  return std::unique_ptr<unsigned char[], FreeDeleter>(static_cast<unsigned char*>(p));
}

}  // namespace latent
