// Issue 24: the shipped build's AVX2 clones of the hazard detector's loops (core/hazard.cpp,
// GCC target_clones) give the same results as its generic code, bit for bit, on rendered frames
// of every method (tests/core/hazard_probe.cpp, built once with and once without the clones).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <string>

namespace {

// The probe's standard output and exit status.
std::pair<std::string, int> RunProbe(const char* probe) {
  std::string out;
  FILE* pipe = popen(probe, "r");
  std::array<char, 65536> buf;
  while (std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  return {out, WEXITSTATUS(pclose(pipe))};
}

TEST(HazardClones, AgreeBitForBitWithTheGenericCode) {
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
  // the clone the loader picks here: the test means most where it is the AVX2 one
  if (!__builtin_cpu_supports("avx2")) std::printf("note: no AVX2 here, both run generic code\n");
#endif
  const auto [clones, clones_status] = RunProbe(VWC_HAZARD_PROBE);
  const auto [generic, generic_status] = RunProbe(VWC_HAZARD_PROBE_GENERIC);
  ASSERT_EQ(clones_status, 0) << clones;
  ASSERT_EQ(generic_status, 0) << generic;
  // the probe prints one line per frame and method, and found hazards (drops and stairs ahead)
  ASSERT_NE(clones.find("hazards "), std::string::npos) << clones;
  EXPECT_EQ(clones.find("hazards 0\n"), std::string::npos) << "no hazard found: nothing compared";
  EXPECT_EQ(clones, generic);
}

}  // namespace
