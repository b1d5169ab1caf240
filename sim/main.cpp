#include <malloc.h>

#include "sim/cli.h"

int main(int argc, char** argv) {
  // Frames of a few hundred KB are allocated on one thread and freed on another several times a
  // second; by default glibc hands such blocks back to the kernel and faults them in again (each
  // first touch of a page is an exit to the hypervisor on a virtual machine). Keep them.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  return vwc::sim::RunCli(argc, argv);
}
