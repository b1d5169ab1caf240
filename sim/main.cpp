#include "sim/cli.h"
#include "sim/prefault.h"

int main(int argc, char** argv) {
  // frames, voices and buffers of a few MB: one heap with huge pages (sim/prefault.h)
  vwc::sim::UseHugePageHeap();
  return vwc::sim::RunCli(argc, argv);
}
