#include "scenes/mesh_import.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "scenes/scene_file.h"

namespace vwc::scenes {

namespace {

// Every check of the readers below fails through this: "FILE:WHERE: what is wrong".
[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& where,
                       const std::string& what) {
  throw SceneError(input::Printable(path.string(), 256) + (where.empty() ? "" : ":" + where) +
                   ": " + what);
}

// A mesh under construction: vertices checked as they come, polygons split into a fan.
struct MeshBuilder {
  const std::filesystem::path& path;
  TriangleMesh mesh;

  void AddVertex(double x, double y, double z, const std::string& where) {
    // finite and of a sane size: NaN, inf or 1e300 would poison every later sum
    for (double v : {x, y, z})
      if (!(std::abs(v) <= input::kMaxCoordinate))
        Fail(path, where,
             "vertex coordinate " + input::ShortNumber(v) + " is not a finite number within " +
                 input::ShortNumber(input::kMaxCoordinate));
    if (mesh.vertices.size() >= input::kMaxMeshVertices)
      Fail(path, where, "more than " + std::to_string(input::kMaxMeshVertices) + " vertices");
    mesh.vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  }
  // A polygon of vertex indices (0-based, each checked), split into triangles (v0, vi, vi+1).
  void AddPolygon(const std::vector<std::int64_t>& corners, const std::string& where) {
    if (corners.size() > input::kMaxPolygonVertices)
      Fail(path, where,
           "a face of " + std::to_string(corners.size()) + " corners (at most " +
               std::to_string(input::kMaxPolygonVertices) + ")");
    for (std::int64_t i : corners)
      if (i < 0 || i >= static_cast<std::int64_t>(mesh.vertices.size()))
        Fail(path, where,
             "vertex index " + std::to_string(i) + " out of range (" +
                 std::to_string(mesh.vertices.size()) + " vertices, counted from 0)");
    for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
      if (mesh.triangles.size() >= input::kMaxMeshTriangles)
        Fail(path, where, "more than " + std::to_string(input::kMaxMeshTriangles) + " triangles");
      mesh.triangles.emplace_back(static_cast<int>(corners[0]), static_cast<int>(corners[k]),
                                  static_cast<int>(corners[k + 1]));
    }
  }
};

// The whitespace-separated words of a line.
std::vector<std::string_view> Words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

std::optional<double> Number(std::string_view word) {
  double v = 0;
  if (input::ScanDouble(word, v) != input::NumberText::kOk) return std::nullopt;
  return v;
}

std::optional<std::int64_t> Integer(std::string_view word) {
  std::int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(word.data(), word.data() + word.size(), v);
  if (word.empty() || ec != std::errc() || ptr != word.data() + word.size()) return std::nullopt;
  return v;
}

// --- Wavefront OBJ: `v x y z`, `f a b c ...` (a, a/t, a/t/n, a//n; negative: from the end) ----

TriangleMesh ReadObj(const std::filesystem::path& path, std::string_view text) {
  MeshBuilder b{path, {}};
  std::size_t line_no = 0;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::vector<std::string_view> w = Words(text.substr(start, end - start));
    start = end + 1;
    const std::string where = std::to_string(++line_no);
    if (w.empty() || w[0][0] == '#') continue;
    if (w[0] == "v") {
      // x y z, then an optional w or colour that the mesh does not need
      std::optional<double> x, y, z;
      if (w.size() >= 4) x = Number(w[1]), y = Number(w[2]), z = Number(w[3]);
      if (!x || !y || !z) Fail(path, where, "v: expected three numbers x y z");
      b.AddVertex(*x, *y, *z, where);
    } else if (w[0] == "f") {
      // each corner among the vertices written so far: 1-based, or negative from the last one
      std::vector<std::int64_t> corners;
      for (std::size_t k = 1; k < w.size() && corners.size() <= input::kMaxPolygonVertices; ++k) {
        const std::optional<std::int64_t> i = Integer(w[k].substr(0, w[k].find('/')));
        if (!i || *i == 0)
          Fail(path, where,
               "f: '" + input::Printable(w[k], 24) +
                   "' is not a vertex index (1-based, or negative)");
        const auto count = static_cast<std::int64_t>(b.mesh.vertices.size());
        if (*i > count || *i < -count)
          Fail(path, where,
               "f: vertex index " + std::to_string(*i) + " out of range (" + std::to_string(count) +
                   " vertices so far)");
        corners.push_back(*i > 0 ? *i - 1 : count + *i);
      }
      b.AddPolygon(corners, where);
    }
    // every other statement (vn, vt, o, g, s, usemtl, mtllib, l, p, ...) has no triangles
  }
  return std::move(b.mesh);
}

// --- PLY: ascii, binary_little_endian, binary_big_endian -------------------------------------

enum class PlyFormat { kAscii, kLittle, kBig };

struct PlyProperty {
  std::string name;
  int size = 0;           // bytes of a value (of an item, for a list)
  bool is_float = false;  // float or double
  bool is_signed = false;
  bool is_list = false;
  int count_size = 0;  // bytes of a list's count
  bool count_signed = false;
};

struct PlyElement {
  std::string name;
  std::int64_t count = 0;
  std::vector<PlyProperty> properties;
};

// A PLY scalar type's size and kind; false for an unknown name.
bool PlyType(std::string_view name, int& size, bool& is_float, bool& is_signed) {
  struct T {
    const char* a;
    const char* b;
    int size;
    bool is_float, is_signed;
  };
  static constexpr T kTypes[] = {
      {"char", "int8", 1, false, true},    {"uchar", "uint8", 1, false, false},
      {"short", "int16", 2, false, true},  {"ushort", "uint16", 2, false, false},
      {"int", "int32", 4, false, true},    {"uint", "uint32", 4, false, false},
      {"float", "float32", 4, true, true}, {"double", "float64", 8, true, true},
  };
  for (const T& t : kTypes)
    if (name == t.a || name == t.b) {
      size = t.size, is_float = t.is_float, is_signed = t.is_signed;
      return true;
    }
  return false;
}

// The header up to end_header: the format, the elements, and where the body starts.
struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  std::size_t body = 0;  // byte offset
  std::size_t lines = 0;
};

PlyHeader ReadPlyHeader(const std::filesystem::path& path, std::string_view text) {
  PlyHeader h;
  bool has_format = false;
  for (std::size_t start = 0;;) {
    if (start >= text.size()) Fail(path, std::to_string(h.lines), "no end_header");
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view line = text.substr(start, end - start);
    const std::vector<std::string_view> w = Words(line);
    start = end + 1;
    const std::string where = std::to_string(++h.lines);
    if (h.lines == 1) {
      if (w.size() != 1 || w[0] != "ply") Fail(path, where, "not a PLY file (no 'ply' line)");
      continue;
    }
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      if (!has_format) Fail(path, where, "format: missing");
      h.body = std::min(start, text.size());  // end_header may end the file without a newline
      return h;
    }
    if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0") Fail(path, where, "format: expected 'format TYPE 1.0'");
      if (w[1] == "ascii")
        h.format = PlyFormat::kAscii;
      else if (w[1] == "binary_little_endian")
        h.format = PlyFormat::kLittle;
      else if (w[1] == "binary_big_endian")
        h.format = PlyFormat::kBig;
      else
        Fail(path, where, "format: unknown '" + input::Printable(w[1], 32) + "'");
      has_format = true;
    } else if (w[0] == "element") {
      const std::optional<std::int64_t> n = w.size() == 3 ? Integer(w[2]) : std::nullopt;
      if (!n || *n < 0) Fail(path, where, "element: expected 'element NAME COUNT'");
      if (static_cast<std::uint64_t>(*n) > input::kMaxMeshTriangles)
        Fail(path, where,
             "element " + input::Printable(w[1], 32) + ": " + std::to_string(*n) +
                 " items, more than the limit of " + std::to_string(input::kMaxMeshTriangles));
      h.elements.push_back({std::string(w[1]), *n, {}});
    } else if (w[0] == "property") {
      if (h.elements.empty()) Fail(path, where, "property: before any element");
      PlyProperty p;
      bool ok = false;
      if (w.size() == 5 && w[1] == "list") {
        bool count_float = false;
        ok = PlyType(w[2], p.count_size, count_float, p.count_signed) && !count_float &&
             PlyType(w[3], p.size, p.is_float, p.is_signed);
        p.is_list = true, p.name = w[4];
      } else if (w.size() == 3) {
        ok = PlyType(w[1], p.size, p.is_float, p.is_signed);
        p.name = w[2];
      }
      if (!ok)
        Fail(path, where,
             "property: expected 'property TYPE NAME' or 'property list "
             "COUNT_TYPE TYPE NAME' with known integer or float types");
      h.elements.back().properties.push_back(p);
    } else {
      Fail(path, where, "'" + input::Printable(w[0], 32) + "' is not a PLY header keyword");
    }
  }
}

// Reads the body's values one after another, ascii words or binary numbers, never past the end.
class PlyBody {
 public:
  PlyBody(const std::filesystem::path& path, std::string_view data, PlyFormat format)
      : path_(path), data_(data), format_(format) {}

  // The next value of `size` bytes (a word in ascii) as a double.
  double Next(int size, bool is_float, bool is_signed, const std::string& where) {
    if (format_ == PlyFormat::kAscii) return NextWord(where);
    if (at_ + static_cast<std::size_t>(size) > data_.size())
      Fail(path_, "", where + ": the file ends before its data");
    std::uint8_t bytes[8];
    std::memcpy(bytes, data_.data() + at_, static_cast<std::size_t>(size));
    at_ += static_cast<std::size_t>(size);
    const bool swap = (format_ == PlyFormat::kBig) == (std::endian::native == std::endian::little);
    if (swap) std::reverse(bytes, bytes + size);
    return Decode(bytes, size, is_float, is_signed);
  }

 private:
  double NextWord(const std::string& where) {
    while (at_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[at_]))) ++at_;
    const std::size_t start = at_;
    while (at_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[at_]))) ++at_;
    if (at_ == start) Fail(path_, "", where + ": the file ends before its data");
    const std::optional<double> v = Number(data_.substr(start, at_ - start));
    if (!v)
      Fail(path_, "",
           where + ": '" + input::Printable(data_.substr(start, at_ - start), 24) +
               "' is not a number");
    return *v;
  }
  static double Decode(const std::uint8_t* b, int size, bool is_float, bool is_signed) {
    auto as = [&](auto v) {
      std::memcpy(&v, b, sizeof(v));
      return static_cast<double>(v);
    };
    if (is_float) return size == 4 ? as(float{}) : as(double{});
    switch (size) {
      case 1:
        return is_signed ? as(std::int8_t{}) : as(std::uint8_t{});
      case 2:
        return is_signed ? as(std::int16_t{}) : as(std::uint16_t{});
      default:
        return is_signed ? as(std::int32_t{}) : as(std::uint32_t{});
    }
  }

  const std::filesystem::path& path_;
  std::string_view data_;
  PlyFormat format_;
  std::size_t at_ = 0;
};

// The smallest number of bytes one item of `e` takes in the body: a binary file must hold them.
std::uint64_t MinItemBytes(const PlyElement& e, PlyFormat format) {
  std::uint64_t n = 0;
  for (const PlyProperty& p : e.properties)
    n += format == PlyFormat::kAscii
             ? 2
             : static_cast<std::uint64_t>(p.is_list ? p.count_size : p.size);
  return n;
}

TriangleMesh ReadPly(const std::filesystem::path& path, std::string_view text) {
  const PlyHeader h = ReadPlyHeader(path, text);
  // every element's items must fit in what follows the header, before anything is reserved
  const std::uint64_t available = text.size() - h.body + (h.format == PlyFormat::kAscii ? 1 : 0);
  std::uint64_t min_bytes = 0;
  for (const PlyElement& e : h.elements) {
    const std::uint64_t item = MinItemBytes(e, h.format);
    if (item > 0 && static_cast<std::uint64_t>(e.count) > (available - min_bytes) / item)
      Fail(path, "",
           "element " + input::Printable(e.name, 32) + ": the file is too short for its " +
               std::to_string(e.count) + " items");
    min_bytes += item * static_cast<std::uint64_t>(e.count);
  }
  MeshBuilder b{path, {}};
  PlyBody body(path, text.substr(h.body), h.format);
  bool has_vertices = false, has_faces = false;
  for (const PlyElement& e : h.elements) {
    // the vertex element's x, y, z, the face element's vertex_indices (or vertex_index)
    int xyz[3] = {-1, -1, -1}, indices = -1;
    for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
      const PlyProperty& p = e.properties[k];
      for (int c = 0; c < 3; ++c)
        if (!p.is_list && p.name == std::string(1, static_cast<char>('x' + c))) xyz[c] = k;
      if (p.is_list && !p.is_float && (p.name == "vertex_indices" || p.name == "vertex_index"))
        indices = k;
    }
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    if (is_vertex && (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0))
      Fail(path, "", "element vertex: needs scalar properties x, y and z");
    if (is_face && indices < 0)
      Fail(path, "", "element face: needs an integer list property vertex_indices");
    if (is_face && !has_vertices) Fail(path, "", "element face: comes before element vertex");
    has_vertices |= is_vertex, has_faces |= is_face;
    for (std::int64_t item = 0; item < e.count; ++item) {
      const std::string where =
          "element " + input::Printable(e.name, 32) + " " + std::to_string(item);
      double v[3] = {0, 0, 0};
      std::vector<std::int64_t> corners;
      for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
        const PlyProperty& p = e.properties[k];
        if (!p.is_list) {
          const double x = body.Next(p.size, p.is_float, p.is_signed, where);
          for (int c = 0; c < 3; ++c)
            if (k == xyz[c]) v[c] = x;
          continue;
        }
        // a list: its count, then that many items
        const double n = body.Next(p.count_size, false, p.count_signed, where);
        if (!(n >= 0) || n > static_cast<double>(input::kMaxPolygonVertices) || n != std::floor(n))
          Fail(path, "",
               where + ": list of " + input::ShortNumber(n) + " items (at most " +
                   std::to_string(input::kMaxPolygonVertices) + ")");
        for (int i = 0; i < static_cast<int>(n); ++i) {
          const double x = body.Next(p.size, p.is_float, p.is_signed, where);
          if (k != indices) continue;
          // a whole number a vertex count can reach, before any cast (ascii gives any double)
          if (!(x >= -1 && x <= static_cast<double>(input::kMaxMeshVertices)) || x != std::floor(x))
            Fail(path, "", where + ": '" + input::ShortNumber(x) + "' is not a vertex index");
          corners.push_back(static_cast<std::int64_t>(x));
        }
      }
      if (is_vertex) b.AddVertex(v[0], v[1], v[2], where);
      if (is_face) b.AddPolygon(corners, where);
    }
  }
  if (!has_vertices) Fail(path, "", "no element vertex");
  if (!has_faces) Fail(path, "", "no element face");
  return std::move(b.mesh);
}

// The file's extension, lower case.
std::string Extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

TriangleMesh ParseMesh(std::string_view bytes, const std::filesystem::path& name) {
  const std::string ext = Extension(name);
  TriangleMesh mesh;
  if (ext == ".obj")
    mesh = ReadObj(name, bytes);
  else if (ext == ".ply")
    mesh = ReadPly(name, bytes);
  else
    Fail(name, "",
         "unsupported mesh format '" + input::Printable(ext, 16) + "' (expected .obj or .ply)");
  if (mesh.triangles.empty()) Fail(name, "", "the file holds no triangles");
  return mesh;
}

TriangleMesh ImportMesh(const std::filesystem::path& path) {
  std::string bytes;
  try {
    bytes = input::ReadBoundedFile(path, input::kMaxMeshFileBytes);
  } catch (const input::InputError& e) {
    throw SceneError(e.what());
  }
  return ParseMesh(bytes, path);
}

}  // namespace vwc::scenes
