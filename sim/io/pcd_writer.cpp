#include "sim/io/pcd_writer.h"

#include <cstring>
#include <sstream>
#include <stdexcept>

namespace vwc::sim {

void PcdTable::Add(const std::string& name, char type, int size, const void* data,
                   std::size_t count) {
  if (count != points_) throw std::logic_error("PCD column " + name + ": wrong length");
  Column c{name, type, size, std::vector<std::uint8_t>(count * size)};
  if (count > 0) std::memcpy(c.bytes.data(), data, count * size);
  columns_.push_back(std::move(c));
}

void PcdTable::AddFloat(const std::string& name, std::vector<float> v) {
  Add(name, 'F', 4, v.data(), v.size());
}
void PcdTable::AddUint32(const std::string& name, std::vector<std::uint32_t> v) {
  Add(name, 'U', 4, v.data(), v.size());
}
void PcdTable::AddUint16(const std::string& name, std::vector<std::uint16_t> v) {
  Add(name, 'U', 2, v.data(), v.size());
}
void PcdTable::AddUint8(const std::string& name, std::vector<std::uint8_t> v) {
  Add(name, 'U', 1, v.data(), v.size());
}

std::string PcdTable::Serialize(std::size_t width, std::size_t height) const {
  if (width * height != points_) width = points_, height = 1;
  // the header, one line per PCD v0.7 keyword
  std::ostringstream h;
  h << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const Column& c : columns_) h << ' ' << c.name;
  h << "\nSIZE";
  for (const Column& c : columns_) h << ' ' << c.size;
  h << "\nTYPE";
  for (const Column& c : columns_) h << ' ' << c.type;
  h << "\nCOUNT";
  for (std::size_t i = 0; i < columns_.size(); ++i) h << " 1";
  h << "\nWIDTH " << width << "\nHEIGHT " << height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
    << points_ << "\nDATA binary\n";
  std::string out = h.str();
  // the points, interleaved field by field
  std::size_t row_bytes = 0;
  for (const Column& c : columns_) row_bytes += c.size;
  const std::size_t header_bytes = out.size();
  out.resize(header_bytes + row_bytes * points_);
  char* dst = out.data() + header_bytes;
  for (std::size_t i = 0; i < points_; ++i)
    for (const Column& c : columns_) {
      std::memcpy(dst, c.bytes.data() + i * c.size, c.size);
      dst += c.size;
    }
  return out;
}

}  // namespace vwc::sim
