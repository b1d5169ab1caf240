// Binary PCD files (PCL's format v0.7) written column by column, byte-for-byte deterministic.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vwc::sim {

class PcdTable {
 public:
  explicit PcdTable(std::size_t points) : points_(points) {}

  void AddFloat(const std::string& name, std::vector<float> values);
  void AddUint32(const std::string& name, std::vector<std::uint32_t> values);
  void AddUint16(const std::string& name, std::vector<std::uint16_t> values);
  void AddUint8(const std::string& name, std::vector<std::uint8_t> values);

  // Unorganized (HEIGHT 1) unless width x height is given and matches the point count.
  std::string Serialize(std::size_t width = 0, std::size_t height = 1) const;

 private:
  struct Column {
    std::string name;
    char type;  // F or U
    int size;   // bytes
    std::vector<std::uint8_t> bytes;
  };
  void Add(const std::string& name, char type, int size, const void* data, std::size_t count);

  std::size_t points_;
  std::vector<Column> columns_;
};

}  // namespace vwc::sim
