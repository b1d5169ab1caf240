// Memory faulted in cheaply. On a virtual machine every first touch of a 4 KiB page is an exit to
// the hypervisor (about 7 us each measured here): a `vwc audio` run of a 30 s scene took 12 500
// page faults, a sixth of its CPU time, most of them in allocations of a few MB (OpenAL Soft's
// 8.5 MB of voices, llvmpipe's context, the frames in flight, the preview buffer).
#pragma once

#include <cstddef>

namespace vwc::sim {

// Asks for huge pages (MADV_HUGEPAGE, where transparent huge pages are enabled) and populates
// the whole pages inside [data, data + bytes) writable (MADV_POPULATE_WRITE, Linux 5.14). Only
// for memory the caller owns; a kernel without either leaves the pages to fault as usual.
void Prefault(void* data, std::size_t bytes);

// The process's heap policy, set at the start of the commands it was measured to help (`vwc
// eval`, `audio`, `sim`; issue 13, docs/process-settings.md) before they start any thread:
// - every thread allocates from glibc's one main heap (M_ARENA_MAX 1): frames allocated on one
//   thread and freed on another are reused in place, and all of the heap gets the next point;
// - the heap grows 128 MB at a time (M_TOP_PAD) and that range is asked for transparent huge
//   pages (MADV_HUGEPAGE), so a few MB cost one fault per 2 MB instead of one per 4 KiB;
// - blocks up to 64 MB come from the heap, not from their own mappings (M_MMAP_THRESHOLD), and
//   freed memory is kept rather than handed back to the kernel and faulted in again
//   (M_TRIM_THRESHOLD 256 MB).
// Measured on the 30 s example scene: 12 500 -> 6 000 page faults, `vwc audio` 0.31 -> 0.26 s
// (medians of 5 interleaved runs), peak RSS +4 MB. Without transparent huge pages (`never`) the
// advice is refused and the heap faults page by page as before.
void UseHugePageHeap();

}  // namespace vwc::sim
