// Large buffers faulted in at once. On a virtual machine every first touch of a 4 KiB page is an
// exit to the hypervisor (about 7 us each measured here): an 11.5 MB preview buffer costs ~20 ms
// of page faults when touched page by page, a fraction of that when populated in one call.
#pragma once

#include <cstddef>

namespace vwc::sim {

// Asks for huge pages (MADV_HUGEPAGE, where transparent huge pages are enabled) and populates
// the whole pages inside [data, data + bytes) writable (MADV_POPULATE_WRITE, Linux 5.14). Only
// for memory the caller owns; a kernel without either leaves the pages to fault as usual.
void Prefault(void* data, std::size_t bytes);

}  // namespace vwc::sim
