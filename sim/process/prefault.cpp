#include "sim/process/prefault.h"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>

namespace vwc::sim {

namespace {

std::uintptr_t RoundUp(std::uintptr_t x, std::uintptr_t to) { return (x + to - 1) / to * to; }
std::uintptr_t RoundDown(std::uintptr_t x, std::uintptr_t to) { return x / to * to; }

}  // namespace

void Prefault(void* data, std::size_t bytes) {
  // the whole pages inside the buffer
  const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  const std::uintptr_t begin = RoundUp(reinterpret_cast<std::uintptr_t>(data), page);
  const std::uintptr_t end = RoundDown(reinterpret_cast<std::uintptr_t>(data) + bytes, page);
  if (end <= begin) return;
  void* const first = reinterpret_cast<void*>(begin);
  // huge pages where the kernel has them, then every page at once (failures are harmless)
  ::madvise(first, end - begin, MADV_HUGEPAGE);
  ::madvise(first, end - begin, MADV_POPULATE_WRITE);
}

void UseHugePageHeap() {
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;  // x86-64's PMD size
  // one heap for every thread, grown 128 MB at a time, large blocks and freed memory kept in it
  ::mallopt(M_ARENA_MAX, 1);
  ::mallopt(M_TOP_PAD, 128 << 20);
  ::mallopt(M_MMAP_THRESHOLD, 64 << 20);
  ::mallopt(M_TRIM_THRESHOLD, 256 << 20);
  // a block larger than the heap's free top makes it grow once by the pad; from that block to
  // the new end of the heap, huge pages where the kernel has them (refused: faults as before)
  void* const grow = std::malloc(1 << 20);
  const std::uintptr_t begin = RoundUp(reinterpret_cast<std::uintptr_t>(grow), kHugePage);
  const std::uintptr_t end = RoundDown(reinterpret_cast<std::uintptr_t>(::sbrk(0)), kHugePage);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  std::free(grow);
}

}  // namespace vwc::sim
