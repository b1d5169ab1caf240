// Reads any PCD file (ASCII, binary, binary_compressed; organized or not) through PCL into named
// columns, for frames written by `vwc render` and for real recordings.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/input/input_checks.h"

namespace vwc::sim {

// Bad input, as everywhere (core/input/input_checks.h): what() names the file or option.
using InputError = input::InputError;

struct PcdData {
  std::size_t width = 0;
  std::size_t height = 1;  // > 1: organized
  std::size_t points = 0;
  std::map<std::string, std::vector<float>> columns;  // every scalar field, as float

  bool Organized() const { return height > 1; }
  bool Has(const std::string& name) const { return columns.count(name) > 0; }
};

// How the PCD module (sim/io/pcd_pcl.cpp) ended: done, the input's fault, or another failure.
enum class PcdStatus { kOk, kBadInput, kFailed };

// Throws InputError "FILE: what is wrong" for a missing, corrupt or truncated file.
PcdData ReadPcd(const std::filesystem::path& path);

}  // namespace vwc::sim

namespace vwc::sim {

// Copies a PCD with every field of every point, in order, adding a uint8 field `label`
// (0 no return / NaN, 1 floor, 2 obstacle); written binary to `out`. Throws InputError.
void WriteLabelledPcd(const std::filesystem::path& input, const std::vector<std::uint8_t>& labels,
                      const std::filesystem::path& out);

}  // namespace vwc::sim

// The PCD module's entry points, defined in sim/io/pcd_pcl.cpp and looked up by name at run time
// (scenes/module.h): declared once here, so that the module and its caller agree on their types.
extern "C" {
vwc::sim::PcdStatus vwc_read_pcd(const char* path, vwc::sim::PcdData* out,
                                 std::string* error) noexcept;
vwc::sim::PcdStatus vwc_write_labelled_pcd(const char* input,
                                           const std::vector<std::uint8_t>* labels, const char* out,
                                           std::string* error) noexcept;
}
