#include "sim/prefault.h"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>

namespace vwc::sim {

void Prefault(void* data, std::size_t bytes) {
  // the whole pages inside the buffer
  const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + page - 1) / page * page;
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) / page * page;
  if (end <= begin) return;
  void* const first = reinterpret_cast<void*>(begin);
  // huge pages where the kernel has them, then every page at once (failures are harmless)
  ::madvise(first, end - begin, MADV_HUGEPAGE);
  ::madvise(first, end - begin, MADV_POPULATE_WRITE);
}

}  // namespace vwc::sim
