#include "scenes/scene_file.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <set>

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "core/units.h"
#include "scenes/builders.h"
#include "scenes/mesh_import.h"
#include "scenes/yaml_reader.h"

namespace vwc::scenes {

namespace {

using core::kDegToRad;
using Keys = std::vector<std::string_view>;

// The door frame of a wall opening, for door leaves that name their wall.
struct DoorFrame {
  Eigen::Vector2d near_m;  // the opening's near side on the wall's centre line
  double yaw_deg = 0;      // direction of the wall, as the rotation of +x
  double width_m = 0.9;
  double height_m = 2.0;
};

// What the object readers share: where the file is, and the walls read so far.
// A stair well's opening in the floor (FORMAT.md "Stairs down"): the centre of its start edge,
// its direction of travel, its width and length.
struct Well {
  Eigen::Vector2d start_m;
  double yaw_deg, width_m, length_m;
  YamlNode node;  // the stairs object, for the message
};

struct Context {
  std::filesystem::path dir;
  std::vector<Well> wells;                                          // stairs down so far
  std::vector<std::pair<YamlNode, std::vector<FloorRect>>> floors;  // z = 0 floors so far
  std::map<std::string, std::vector<DoorFrame>> walls;
  std::set<std::string> names;  // object names given so far: unique
};

// What an object's reader makes of its fields.
struct Body {
  TriangleMesh mesh;
  Motion motion;
  std::optional<SemanticClass> semantic;  // a default class that depends on the fields
};

// Heading of a direction on the floor: 0 = +y, counter-clockwise positive (scenes/trajectory.h).
double HeadingDeg(const Eigen::Vector2d& d) { return std::atan2(-d.x(), d.y()) / kDegToRad; }

// Direction angle of a vector as the rotation of +x (walls, door leaves).
double DirectionDeg(const Eigen::Vector2d& d) { return std::atan2(d.y(), d.x()) / kDegToRad; }

// A position on the floor [x, y], or lifted [x, y, z].
Eigen::Vector3d Position(const YamlNode& n, std::string_view key) {
  const std::optional<YamlNode> p = n.Optional(key);
  if (!p) return Eigen::Vector3d::Zero();
  const std::vector<double> v = p->AsDoubles(2, 3);
  return {v[0], v[1], v.size() > 2 ? v[2] : 0.0};
}

Eigen::Vector2d Point(const YamlNode& n, std::string_view key) {
  const std::optional<YamlNode> p = n.Optional(key);
  return p ? p->AsVector2() : Eigen::Vector2d::Zero();
}

// A list of [x, y] points, at least `min_count`, no point repeating the previous one.
std::vector<Eigen::Vector2d> Points(const YamlNode& list, std::size_t min_count) {
  const std::vector<YamlNode> items = list.Items();
  if (items.size() < min_count)
    list.Fail("expected at least " + std::to_string(min_count) + " points, got " +
              std::to_string(items.size()));
  std::vector<Eigen::Vector2d> points;
  for (const YamlNode& item : items) {
    points.push_back(item.AsVector2());
    if (points.size() > 1 && (points.back() - points[points.size() - 2]).norm() < 1e-9)
      item.Fail("repeats the previous point");
  }
  return points;
}

// --- the object types ---------------------------------------------------------------------------

std::vector<FloorRect> Rects(const YamlNode& list) {
  std::vector<FloorRect> rects;
  for (const YamlNode& item : list.Items()) {
    const std::vector<double> v = item.AsDoubles(4, 4);
    // [x0, y0, x1, y1] with the second corner above and right of the first
    if (v[2] <= v[0]) item.Fail("x1 must be larger than x0 in [x0, y0, x1, y1]");
    if (v[3] <= v[1]) item.Fail("y1 must be larger than y0 in [x0, y0, x1, y1]");
    rects.push_back({v[0], v[1], v[2], v[3]});
  }
  if (rects.empty()) list.Fail("expected at least one rectangle");
  return rects;
}

Body ReadFloor(const YamlNode& n, Context& ctx) {
  const std::vector<FloorRect> rects = Rects(n.Required("rects_m"));
  const double z_m = n.Double("z_m", 0.0);
  // the floor level: it must leave every stair well open (checked once all objects are read)
  if (z_m == 0.0) ctx.floors.emplace_back(n.Required("rects_m"), rects);
  return {MakeFloor(rects, z_m), {}, {}};
}

Body ReadCeiling(const YamlNode& n, Context&) {
  TriangleMesh m =
      MakeFloor(Rects(n.Required("rects_m")), n.Required("height_m").AsDouble(Bounds::Positive()));
  // a ceiling faces down
  for (Eigen::Vector3i& t : m.triangles) std::swap(t[1], t[2]);
  return {m, {}, {}};
}

struct Polyline {
  std::vector<Eigen::Vector2d> points;  // closed ones repeat the first point at the end
  bool closed = false;
};

Polyline WallLine(const YamlNode& n) {
  Polyline line;
  const bool ends = n.Has("from_m") || n.Has("to_m");
  if (ends == n.Has("points_m")) n.Fail("give either from_m and to_m, or points_m");
  if (ends) return {{n.Required("from_m").AsVector2(), n.Required("to_m").AsVector2()}, false};
  line.points = Points(n.Required("points_m"), 2);
  line.closed = n.Bool("closed", false);
  if (line.closed) line.points.push_back(line.points.front());
  return line;
}

// Places each opening on the segment that holds it; returns per segment its openings.
std::vector<std::vector<Opening>> PlaceOpenings(const YamlNode& n, const Polyline& line,
                                                double height_m) {
  std::vector<std::vector<Opening>> per_segment(line.points.size() - 1);
  const std::optional<YamlNode> list = n.Optional("openings");
  if (!list) return per_segment;
  std::vector<std::pair<double, double>> taken;  // [start, end] along the polyline
  for (const YamlNode& item : list->Items()) {
    item.AllowKeys({"offset_m", "width_m", "height_m"});
    Opening o{item.Required("offset_m").AsDouble(Bounds::NonNegative()),
              item.Double("width_m", 0.9, Bounds::Positive()),
              item.Double("height_m", 2.0, Bounds::Between(0.1, height_m))};
    // the opening must lie within one segment and not overlap another
    double start = 0;
    std::size_t s = 0;
    for (; s + 1 < line.points.size(); ++s) {
      const double len = (line.points[s + 1] - line.points[s]).norm();
      if (o.offset_m < start + len) break;
      start += len;
    }
    const YamlNode at = item.Required("offset_m");
    if (s + 1 == line.points.size()) at.Fail("the opening starts beyond the end of the wall");
    if (o.offset_m + o.width_m > start + (line.points[s + 1] - line.points[s]).norm() + 1e-9)
      at.Fail("the opening runs past the end of its wall segment");
    for (const auto& [a, b] : taken)
      if (o.offset_m < b && o.offset_m + o.width_m > a) at.Fail("overlaps another opening");
    taken.emplace_back(o.offset_m, o.offset_m + o.width_m);
    o.offset_m -= start;
    per_segment[s].push_back(o);
  }
  return per_segment;
}

Body ReadWall(const YamlNode& n, Context& ctx) {
  const Polyline line = WallLine(n);
  const double height_m = n.Double("height_m", 2.6, Bounds::Positive());
  const double thickness_m = n.Double("thickness_m", 0.1, Bounds::Positive());
  const std::vector<std::vector<Opening>> openings = PlaceOpenings(n, line, height_m);
  Body body;
  std::vector<DoorFrame> frames;
  const std::size_t segments = line.points.size() - 1;
  for (std::size_t s = 0; s < segments; ++s) {
    const Eigen::Vector2d a = line.points[s], b = line.points[s + 1], dir = (b - a).normalized();
    // segments run on by half a thickness at corners, so the corners are solid
    const double ext_a = (s > 0 || line.closed) ? thickness_m / 2 : 0.0;
    const double ext_b = (s + 1 < segments || line.closed) ? thickness_m / 2 : 0.0;
    WallSpec spec{a - ext_a * dir, b + ext_b * dir, height_m, thickness_m, openings[s]};
    for (Opening& o : spec.openings) {
      frames.push_back({a + o.offset_m * dir, DirectionDeg(dir), o.width_m, o.height_m});
      o.offset_m += ext_a;
    }
    body.mesh.Append(MakeWall(spec));
  }
  if (const std::optional<YamlNode> name = n.Optional("name")) ctx.walls[name->AsString()] = frames;
  return body;
}

Body ReadBox(const YamlNode& n, Context&) {
  BoxSpec spec{Position(n, "position_m"), n.Required("size_m").AsVector3(Bounds::Positive()),
               n.Double("yaw_deg", 0.0)};
  return {MakeBox(spec), {}, {}};
}

Body ReadCylinder(const YamlNode& n, Context&) {
  CylinderSpec spec{Position(n, "position_m"), n.Required("radius_m").AsDouble(Bounds::Positive()),
                    n.Required("height_m").AsDouble(Bounds::Positive()),
                    n.Int("segments", 16, Bounds::Between(3, 64))};
  return {MakeCylinder(spec), {}, {}};
}

Body ReadPole(const YamlNode& n, Context&) {
  CylinderSpec spec{Position(n, "position_m"), n.Double("radius_m", 0.03, Bounds::Positive()),
                    n.Required("height_m").AsDouble(Bounds::Positive()),
                    n.Int("segments", 12, Bounds::Between(3, 64))};
  return {MakeCylinder(spec), {}, {}};
}

Body ReadTable(const YamlNode& n, Context&) {
  TableSpec spec;
  spec.center_m = Point(n, "position_m");
  spec.top_size_m = n.Required("size_m").AsVector2(Bounds::Positive());
  spec.height_m = n.Double("height_m", spec.height_m, Bounds::Positive());
  spec.top_thickness_m =
      n.Double("top_thickness_m", spec.top_thickness_m, Bounds{0, spec.height_m, true});
  spec.leg_radius_m = n.Double("leg_radius_m", spec.leg_radius_m, Bounds::Positive());
  // the legs must stand under the top
  if (2 * spec.leg_radius_m >= spec.top_size_m.minCoeff())
    n.Required("leg_radius_m")
        .Fail("legs " + input::ShortNumber(2 * spec.leg_radius_m) +
              " m wide do not fit under a top " + input::ShortNumber(spec.top_size_m.minCoeff()) +
              " m wide");
  const double max_inset = spec.top_size_m.minCoeff() / 2 - spec.leg_radius_m;
  spec.leg_inset_m = n.Double("leg_inset_m", std::min(spec.leg_inset_m, max_inset),
                              Bounds::Between(spec.leg_radius_m, max_inset));
  spec.leg_square = n.Bool("square_legs", false);
  spec.yaw_deg = n.Double("yaw_deg", 0.0);
  return {MakeTable(spec), {}, {}};
}

Body ReadChair(const YamlNode& n, Context&) {
  ChairSpec spec;
  spec.center_m = Point(n, "position_m");
  spec.seat_size_m = n.Double("seat_size_m", spec.seat_size_m, Bounds::Positive());
  spec.seat_height_m = n.Double("seat_height_m", spec.seat_height_m, Bounds{0.05, 2.0, true});
  spec.back_height_m = n.Double("back_height_m", spec.back_height_m, Bounds::Positive());
  spec.leg_size_m = n.Double("leg_size_m", spec.leg_size_m, Bounds{0, spec.seat_size_m / 2, true});
  spec.yaw_deg = n.Double("yaw_deg", 0.0);
  return {MakeChair(spec), {}, {}};
}

// Boards at the given heights (their top faces), optionally between two side panels.
Body ReadShelf(const YamlNode& n, Context&) {
  const Eigen::Vector2d size = n.Required("size_m").AsVector2(Bounds::Positive());
  const double board = n.Double("board_thickness_m", 0.02, Bounds::Positive());
  const std::vector<double> heights =
      n.Required("heights_m").AsDoubles(1, 32, Bounds{board, 5.0, false});
  const bool sides = n.Bool("sides", false);
  TriangleMesh m;
  for (double h : heights) m.Append(MakeBox({{0, 0, h - board}, {size.x(), size.y(), board}, 0}));
  if (sides)
    for (double s : {-1.0, 1.0})
      m.Append(MakeBox({{s * (size.x() / 2 + board / 2), 0, 0},
                        {board, size.y(), *std::max_element(heights.begin(), heights.end())},
                        0}));
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.linear() = Eigen::AngleAxisf(static_cast<float>(n.Double("yaw_deg", 0.0) * kDegToRad),
                                 Eigen::Vector3f::UnitZ())
                   .toRotationMatrix();
  T.translation() = Position(n, "position_m").cast<float>();
  m.Transform(T);
  return {m, {}, {}};
}

Body ReadStairs(const YamlNode& n, Context& ctx) {
  StairsSpec spec;
  spec.down = n.Required("going").AsChoice({"up", "down"}) == "down";
  spec.start_m = Point(n, "start_m");
  spec.yaw_deg = n.Double("yaw_deg", 0.0);
  spec.steps = n.Int("steps", spec.steps, Bounds::Between(1, 100));
  spec.rise_m = n.Double("rise_m", spec.rise_m, Bounds{0, 0.5, true});
  spec.run_m = n.Double("run_m", spec.run_m, Bounds{0, 1.0, true});
  spec.width_m = n.Double("width_m", spec.width_m, Bounds::Positive());
  spec.landing_length_m =
      n.Double("landing_length_m", spec.landing_length_m, Bounds::NonNegative());
  if (spec.down)
    ctx.wells.push_back({spec.start_m, spec.yaw_deg, spec.width_m,
                         spec.steps * spec.run_m + spec.landing_length_m, n});
  return {MakeStairs(spec), {}, spec.down ? SemanticClass::kStairsDown : SemanticClass::kStairsUp};
}

Body ReadRamp(const YamlNode& n, Context&) {
  RampSpec spec;
  spec.start_m = Point(n, "start_m");
  spec.yaw_deg = n.Double("yaw_deg", 0.0);
  spec.length_m = n.Double("length_m", spec.length_m, Bounds::Positive());
  spec.width_m = n.Double("width_m", spec.width_m, Bounds::Positive());
  spec.rise_m = n.Double("rise_m", spec.rise_m, Bounds::Positive());
  return {MakeRamp(spec), {}, {}};
}

// The frame of a door leaf: from a named wall's opening, or given by hinge_m and yaw_deg.
DoorFrame DoorFrameOf(const YamlNode& n, const Context& ctx) {
  if (!n.Has("wall")) return {Point(n, "hinge_m"), n.Double("yaw_deg", 0.0), 0.9, 2.0};
  if (n.Has("hinge_m") || n.Has("yaw_deg"))
    n.Fail("a door in a wall takes its hinge from the opening: give wall or hinge_m, not both");
  const YamlNode wall = n.Required("wall");
  const auto it = ctx.walls.find(wall.AsString());
  if (it == ctx.walls.end()) wall.Fail("no wall named '" + wall.AsString() + "' before this door");
  const int count = static_cast<int>(it->second.size());
  if (count == 0) wall.Fail("the wall '" + wall.AsString() + "' has no openings");
  const int i = n.Int("opening", 0, Bounds::Between(0, count - 1));
  return it->second[i];
}

Body ReadDoor(const YamlNode& n, Context& ctx) {
  DoorFrame f = DoorFrameOf(n, ctx);
  f.width_m = n.Double("width_m", f.width_m, Bounds::Positive());
  f.height_m = n.Double("height_m", f.height_m, Bounds::Positive());
  const double thickness_m = n.Double("thickness_m", 0.04, Bounds::Positive());
  // hinged at the near or far side of the frame, then swung open about the hinge
  const std::optional<YamlNode> hinge = n.Optional("hinge");
  if (hinge && hinge->AsChoice({"near", "far"}) == "far") {
    const double a = f.yaw_deg * kDegToRad;
    f.near_m += f.width_m * Eigen::Vector2d(std::cos(a), std::sin(a));
    f.yaw_deg += 180.0;
  }
  const double yaw_deg = f.yaw_deg + n.Double("open_deg", 0.0, Bounds::Between(-180, 180));
  const Eigen::Vector2d c =
      f.near_m +
      f.width_m / 2 * Eigen::Vector2d(std::cos(yaw_deg * kDegToRad), std::sin(yaw_deg * kDegToRad));
  return {MakeBox({{c.x(), c.y(), 0}, {f.width_m, thickness_m, f.height_m}, yaw_deg}), {}, {}};
}

// Waypoints of a path walked at a constant speed from start_s.
std::vector<Motion::Waypoint> PathWaypoints(const YamlNode& path) {
  path.AllowKeys({"points_m", "speed_m_s", "start_s"});
  const std::vector<Eigen::Vector2d> points = Points(path.Required("points_m"), 2);
  const double speed = path.Required("speed_m_s").AsDouble(Bounds{0, 10, true});
  double t = path.Double("start_s", 0.0, Bounds::NonNegative());
  std::vector<Motion::Waypoint> waypoints;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i > 0) t += (points[i] - points[i - 1]).norm() / speed;
    waypoints.push_back({t, points[i]});
  }
  return waypoints;
}

std::vector<Motion::Waypoint> TimedWaypoints(const YamlNode& list) {
  std::vector<Motion::Waypoint> waypoints;
  for (const YamlNode& item : list.Items()) {
    item.AllowKeys({"t_s", "position_m"});
    const YamlNode t = item.Required("t_s");
    Motion::Waypoint w{t.AsDouble(Bounds::NonNegative()), item.Required("position_m").AsVector2()};
    if (!waypoints.empty() && w.t_s <= waypoints.back().t_s)
      t.Fail("waypoint time going backwards");
    waypoints.push_back(w);
  }
  if (waypoints.empty()) list.Fail("expected at least one waypoint");
  return waypoints;
}

Body ReadPerson(const YamlNode& n, Context&) {
  PersonSpec spec;
  spec.height_m = n.Double("height_m", spec.height_m, Bounds::Between(0.5, 2.5));
  spec.shoulder_width_m = n.Double("shoulder_width_m", spec.shoulder_width_m, Bounds::Positive());
  Body body{MakePerson(spec), {}, {}};
  // standing still, walking a path at a speed, or following timed waypoints
  const int ways = n.Has("position_m") + n.Has("path") + n.Has("waypoints");
  if (ways != 1) n.Fail("give exactly one of position_m (standing), path or waypoints");
  if (n.Has("path")) body.motion.waypoints = PathWaypoints(n.Required("path"));
  if (n.Has("waypoints")) body.motion.waypoints = TimedWaypoints(n.Required("waypoints"));
  if (n.Has("position_m")) {
    Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
    T.linear() = Eigen::AngleAxisf(static_cast<float>(n.Double("yaw_deg", 0.0) * kDegToRad),
                                   Eigen::Vector3f::UnitZ())
                     .toRotationMatrix();
    T.translation() = Position(n, "position_m").cast<float>();
    body.mesh.Transform(T);
  } else if (n.Has("yaw_deg")) {
    n.Required("yaw_deg").Fail("a walking person faces where they walk; yaw_deg is for standing");
  }
  return body;
}

Body ReadMesh(const YamlNode& n, Context& ctx) {
  const YamlNode file = n.Required("file");
  const std::filesystem::path path = ctx.dir / file.AsString();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    file.Fail("mesh file not found: " + path.string());
  TriangleMesh m;
  try {
    m = ImportMesh(path);
  } catch (const SceneError& e) {
    file.Fail(e.what());
  }
  // y-up files (most OBJ exporters) are turned to z-up, then scaled, turned and placed
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  const std::optional<YamlNode> up = n.Optional("up_axis");
  if (up && up->AsChoice({"z", "y"}) == "y")
    T.linear() = Eigen::AngleAxisf(static_cast<float>(M_PI / 2), Eigen::Vector3f::UnitX())
                     .toRotationMatrix();
  const float scale = static_cast<float>(n.Double("scale", 1.0, Bounds{0, 1000, true}));
  for (Eigen::Vector3f& v : m.vertices) v = scale * (T * v);
  Eigen::Isometry3f P = Eigen::Isometry3f::Identity();
  P.linear() = Eigen::AngleAxisf(static_cast<float>(n.Double("yaw_deg", 0.0) * kDegToRad),
                                 Eigen::Vector3f::UnitZ())
                   .toRotationMatrix();
  P.translation() = Position(n, "position_m").cast<float>();
  m.Transform(P);
  return {m, {}, {}};
}

// Every object type: its name, default class and material, its own keys, its reader.
struct ObjectType {
  std::string_view name;
  SemanticClass semantic;
  std::string_view material;
  Keys keys;
  Body (*read)(const YamlNode&, Context&);
};

const std::vector<ObjectType>& ObjectTypes() {
  using C = SemanticClass;
  static const std::vector<ObjectType> kTypes = {
      {"floor", C::kFloor, "grey_carpet", {"rects_m", "z_m"}, &ReadFloor},
      {"ceiling", C::kCeiling, "white_wall", {"rects_m", "height_m"}, &ReadCeiling},
      {"wall",
       C::kWall,
       "white_wall",
       {"from_m", "to_m", "points_m", "closed", "height_m", "thickness_m", "openings"},
       &ReadWall},
      {"box", C::kClutter, "wood", {"position_m", "size_m", "yaw_deg"}, &ReadBox},
      {"cylinder",
       C::kClutter,
       "plastic",
       {"position_m", "radius_m", "height_m", "segments"},
       &ReadCylinder},
      {"pole", C::kPole, "metal", {"position_m", "radius_m", "height_m", "segments"}, &ReadPole},
      {"table",
       C::kFurniture,
       "wood",
       {"position_m", "size_m", "height_m", "top_thickness_m", "leg_radius_m", "leg_inset_m",
        "square_legs", "yaw_deg"},
       &ReadTable},
      {"chair",
       C::kFurniture,
       "plastic",
       {"position_m", "seat_size_m", "seat_height_m", "back_height_m", "leg_size_m", "yaw_deg"},
       &ReadChair},
      {"shelf",
       C::kFurniture,
       "wood",
       {"position_m", "size_m", "heights_m", "board_thickness_m", "sides", "yaw_deg"},
       &ReadShelf},
      {"stairs",
       C::kStairsUp,
       "concrete",
       {"going", "start_m", "yaw_deg", "steps", "rise_m", "run_m", "width_m", "landing_length_m"},
       &ReadStairs},
      {"ramp",
       C::kRamp,
       "linoleum",
       {"start_m", "yaw_deg", "length_m", "width_m", "rise_m"},
       &ReadRamp},
      {"door",
       C::kDoor,
       "wood",
       {"wall", "opening", "hinge", "hinge_m", "yaw_deg", "width_m", "height_m", "thickness_m",
        "open_deg"},
       &ReadDoor},
      {"person",
       C::kPerson,
       "skin_clothes",
       {"height_m", "shoulder_width_m", "position_m", "yaw_deg", "path", "waypoints"},
       &ReadPerson},
      {"mesh",
       C::kClutter,
       "plastic",
       {"file", "position_m", "yaw_deg", "scale", "up_axis"},
       &ReadMesh},
  };
  return kTypes;
}

std::string TypeNames() {
  std::string s;
  for (const ObjectType& t : ObjectTypes()) s += (s.empty() ? "" : ", ") + std::string(t.name);
  return s;
}

// --- materials, classes, objects
// ------------------------------------------------------------------

std::vector<Material> ReadMaterials(const std::optional<YamlNode>& list) {
  std::vector<Material> materials = BuiltinMaterials();
  if (!list) return materials;
  std::set<std::string> defined;
  for (const YamlNode& item : list->Items()) {
    item.AllowKeys({"name", "reflectivity", "specular"});
    Material m{item.Required("name").AsString(),
               item.Required("reflectivity").AsDouble(Bounds::Between(0, 1)),
               item.Bool("specular", false)};
    if (!defined.insert(m.name).second)
      item.Required("name").Fail("material '" + m.name + "' is defined twice");
    // a built-in name is overridden, a new name is added
    auto it = std::find_if(materials.begin(), materials.end(),
                           [&](const Material& b) { return b.name == m.name; });
    if (it != materials.end())
      *it = m;
    else
      materials.push_back(m);
  }
  return materials;
}

std::optional<int> FindMaterial(std::string_view name, const std::vector<Material>& materials) {
  for (std::size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

int MaterialIndex(const YamlNode& n, const std::vector<Material>& materials) {
  const std::string name = n.AsString();
  if (const std::optional<int> i = FindMaterial(name, materials)) return *i;
  std::string known;
  for (const Material& m : materials) known += (known.empty() ? "" : ", ") + m.name;
  n.Fail("unknown material '" + name + "' (expected " + known + ")");
}

SemanticClass ClassOf(const YamlNode& n) {
  const std::optional<SemanticClass> c = ClassFromName(n.AsString());
  if (c && *c != SemanticClass::kNone) return *c;
  std::string known;
  for (int i = 1; i < kClassCount; ++i)
    known += (i > 1 ? ", " : "") + std::string(ClassName(static_cast<SemanticClass>(i)));
  n.Fail("unknown class '" + n.AsString() + "' (expected " + known + ")");
}

// One item of `objects`: a map with one key, the type, holding the object's fields.
SceneObject ReadObject(const YamlNode& item, const Scene& scene, Context& ctx) {
  const auto entries = item.Entries();
  if (entries.empty()) item.Fail("expected an object type (" + TypeNames() + ")");
  if (entries.size() > 1)
    item.Keys()[1].Fail("unexpected key next to the type '" + entries[0].first +
                        "' (indent the object's fields under it)");
  // not a structured binding: clang 14 (the fuzz build) cannot capture one in a lambda
  const std::string& type_name = entries[0].first;
  const YamlNode& n = entries[0].second;
  const auto& types = ObjectTypes();
  const auto type = std::find_if(types.begin(), types.end(),
                                 [&](const ObjectType& t) { return t.name == type_name; });
  if (type == types.end())
    item.Fail("unknown object type '" + type_name + "' (expected " + TypeNames() + ")");
  // the type's own keys and the common ones
  Keys keys = type->keys;
  keys.insert(keys.end(), {"name", "class", "material"});
  n.AllowKeys(keys);
  SceneObject object;
  object.id = static_cast<std::uint16_t>(scene.objects.size() + 1);
  object.name = n.String("name", std::string(type->name) + "_" + std::to_string(object.id));
  if (!ctx.names.insert(object.name).second)
    n.Required("name").Fail("the name '" + object.name + "' is already taken");
  Body body = type->read(n, ctx);
  object.semantic = body.semantic.value_or(type->semantic);
  if (const auto c = n.Optional("class")) object.semantic = ClassOf(*c);
  const auto material = n.Optional("material");
  object.material = material ? MaterialIndex(*material, scene.materials)
                             : FindMaterial(type->material, scene.materials).value();
  object.mesh = std::move(body.mesh);
  object.motion = std::move(body.motion);
  return object;
}

// --- the trajectory
// -------------------------------------------------------------------------------

// Keyframes; every field but t_s keeps the previous keyframe's value when omitted.
std::vector<DeviceKeyframe> ReadKeyframes(const YamlNode& list) {
  std::vector<DeviceKeyframe> keys;
  DeviceKeyframe k;
  for (const YamlNode& item : list.Items()) {
    item.AllowKeys({"t_s", "position_m", "height_m", "yaw_deg", "tilt_deg", "roll_deg"});
    const YamlNode t = item.Required("t_s");
    k.t_s = t.AsDouble(Bounds::NonNegative());
    if (!keys.empty() && k.t_s <= keys.back().t_s) t.Fail("keyframe time going backwards");
    if (const auto p = item.Optional("position_m")) k.position_m = p->AsVector2();
    k.height_m = item.Double("height_m", k.height_m, Bounds::Between(0.3, 2.5));
    k.yaw_deg = item.Double("yaw_deg", k.yaw_deg);
    k.tilt_deg = item.Double("tilt_deg", k.tilt_deg, Bounds::Between(-90, 90));
    k.roll_deg = item.Double("roll_deg", k.roll_deg, Bounds::Between(-90, 90));
    keys.push_back(k);
  }
  if (keys.empty()) list.Fail("expected at least one keyframe");
  return keys;
}

// A path walked at a speed: a keyframe at every point, yaw along the segment, turning on the
// spot at corners at turn_rate_deg_s.
std::vector<DeviceKeyframe> ReadPath(const YamlNode& n) {
  n.AllowKeys(
      {"points_m", "speed_m_s", "height_m", "tilt_deg", "roll_deg", "start_s", "turn_rate_deg_s"});
  const std::vector<Eigen::Vector2d> points = Points(n.Required("points_m"), 2);
  const double speed = n.Required("speed_m_s").AsDouble(Bounds{0, 3, true});
  const double turn_rate = n.Double("turn_rate_deg_s", 90.0, Bounds::Positive());
  DeviceKeyframe k;
  k.height_m = n.Double("height_m", k.height_m, Bounds::Between(0.3, 2.5));
  k.tilt_deg = n.Double("tilt_deg", k.tilt_deg, Bounds::Between(-90, 90));
  k.roll_deg = n.Double("roll_deg", k.roll_deg, Bounds::Between(-90, 90));
  k.t_s = n.Double("start_s", 0.0, Bounds::NonNegative());
  k.position_m = points[0];
  k.yaw_deg = HeadingDeg(points[1] - points[0]);
  std::vector<DeviceKeyframe> keys = {k};
  for (std::size_t i = 1; i < points.size(); ++i) {
    // walk the segment, then turn towards the next one (yaw unwrapped to the nearest turn)
    k.t_s += (points[i] - points[i - 1]).norm() / speed;
    k.position_m = points[i];
    keys.push_back(k);
    if (i + 1 == points.size()) break;
    const double turn = std::remainder(HeadingDeg(points[i + 1] - points[i]) - k.yaw_deg, 360.0);
    if (std::abs(turn) < 1e-6) continue;
    k.t_s += std::abs(turn) / turn_rate;
    k.yaw_deg += turn;
    keys.push_back(k);
  }
  return keys;
}

Trajectory ReadTrajectory(const YamlNode& n) {
  n.AllowKeys({"orientation", "keyframes", "path", "walking"});
  Trajectory tr;
  const std::optional<YamlNode> orientation = n.Optional("orientation");
  if (orientation && orientation->AsChoice({"portrait", "landscape"}) == "landscape")
    tr.orientation = HoldOrientation::kLandscape;
  if (n.Has("keyframes") == n.Has("path")) n.Fail("give either keyframes or path");
  tr.keyframes =
      n.Has("path") ? ReadPath(n.Required("path")) : ReadKeyframes(n.Required("keyframes"));
  if (const auto w = n.Optional("walking")) {
    w->AllowKeys({"bob_amplitude_m", "sway_amplitude_m", "step_frequency_hz"});
    tr.walking.bob_amplitude_m = w->Double("bob_amplitude_m", 0.0, Bounds::Between(0, 0.1));
    tr.walking.sway_amplitude_m = w->Double("sway_amplitude_m", 0.0, Bounds::Between(0, 0.2));
    tr.walking.step_frequency_hz =
        w->Double("step_frequency_hz", tr.walking.step_frequency_hz, Bounds::Between(0.2, 5));
  }
  return tr;
}

// --- the document
// ---------------------------------------------------------------------------------

// A sensor given as a relative file path is relative to the scene file.
std::string SensorOf(const YamlNode& root, const std::filesystem::path& dir) {
  const std::string s = root.String("sensor", "phab2pro");
  const std::filesystem::path p(s);
  const bool is_file = p.extension() == ".yaml" || p.extension() == ".yml";
  return is_file && p.is_relative() ? (dir / p).lexically_normal().string() : s;
}

// Whether a floor rectangle and a well's opening overlap with some area (touching is fine):
// separating axes of the two rectangles, the floor's x and y and the well's own two.
bool Overlaps(const FloorRect& r, const Well& w) {
  const double a = w.yaw_deg * kDegToRad;
  const Eigen::Vector2d along(-std::sin(a), std::cos(a)), across(std::cos(a), std::sin(a));
  const Eigen::Vector2d mid = w.start_m + along * (w.length_m / 2);
  const Eigen::Vector2d half_along = along * (w.length_m / 2),
                        half_across = across * (w.width_m / 2);
  const Eigen::Vector2d centre((r.x0_m + r.x1_m) / 2, (r.y0_m + r.y1_m) / 2);
  const Eigen::Vector2d half((r.x1_m - r.x0_m) / 2, (r.y1_m - r.y0_m) / 2);
  constexpr double kTouch_m = 1e-6;
  for (const Eigen::Vector2d& axis :
       {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1), along, across}) {
    const double reach = std::abs(axis.dot(half_along)) + std::abs(axis.dot(half_across)) +
                         std::abs(axis.x()) * half.x() + std::abs(axis.y()) * half.y();
    if (std::abs(axis.dot(mid - centre)) >= reach - kTouch_m) return false;
  }
  return true;
}

// FORMAT.md "Stairs down": the floor rectangles leave every well open.
void CheckWellsOpen(const Context& ctx) {
  for (const Well& w : ctx.wells)
    for (const auto& [node, rects] : ctx.floors)
      for (std::size_t i = 0; i < rects.size(); ++i)
        if (Overlaps(rects[i], w))
          node.Items()[i].Fail("this floor rectangle covers the stair well of " + w.node.Field() +
                               " (line " + std::to_string(w.node.Line()) +
                               "); leave the well open (FORMAT.md, Stairs down)");
}

// The scene's name becomes a part of output file names (the worst frames' pictures): a plain
// file name (docs/limits-and-errors.md), refused here before any work starts.
void CheckName(const YamlNode& root, const std::string& name) {
  const std::string why = input::FileNameProblem(name, input::kMaxNameChars);
  if (why.empty()) return;
  if (root.Has("name")) root.Required("name").Fail(why);
  root.Fail("name (from the file name): " + why);
}

std::string OutsideWorld(double reach_m) {
  return "reaches " + input::ShortNumber(reach_m) + " m from the origin; the world's limit is +-" +
         input::ShortNumber(input::kMaxWorldExtentM) + " m in x, y and z";
}

// Every vertex of an object within the world's limit (the hazard truth maps the floor plan).
void CheckInsideWorld(const YamlNode& item, const TriangleMesh& mesh) {
  double reach_m = 0;
  for (const Eigen::Vector3f& v : mesh.vertices)
    reach_m = std::max<double>(reach_m, v.cwiseAbs().maxCoeff());
  if (!(reach_m <= input::kMaxWorldExtentM)) item.Fail("the object " + OutsideWorld(reach_m));
}

// Every keyframe of the device within the world's limit.
void CheckInsideWorld(const YamlNode& n, const Trajectory& trajectory) {
  double reach_m = 0;
  for (const DeviceKeyframe& k : trajectory.keyframes)
    reach_m = std::max(reach_m, k.position_m.cwiseAbs().maxCoeff());
  if (!(reach_m <= input::kMaxWorldExtentM)) n.Fail("the device " + OutsideWorld(reach_m));
}

Scene ReadScene(const YamlNode& root, const std::filesystem::path& file_name) {
  root.AllowKeys(
      {"name", "description", "duration_s", "sensor", "materials", "objects", "trajectory"});
  Scene scene;
  scene.source_file = file_name.string();
  scene.name = root.String("name", file_name.stem().string());
  CheckName(root, scene.name);
  scene.description = root.String("description", "");
  if (scene.description.find('\n') != std::string::npos)
    root.Required("description").Fail("must be one line (vwc scenes prints it)");
  scene.duration_s = root.Required("duration_s").AsDouble(Bounds{0, 3600, true});
  Context ctx;
  ctx.dir = file_name.parent_path();
  scene.sensor = SensorOf(root, ctx.dir);
  if (const std::optional<YamlNode> sensor = root.Optional("sensor"))
    scene.sensor_origin = input::Printable(file_name.string(), 256) + ":" +
                          std::to_string(sensor->Line()) + ":" + std::to_string(sensor->Column());
  scene.materials = ReadMaterials(root.Optional("materials"));
  const std::vector<YamlNode> items = root.Required("objects").Items();
  if (items.size() > 65535) root.Required("objects").Fail("more than 65535 objects");
  for (const YamlNode& item : items) {
    scene.objects.push_back(ReadObject(item, scene, ctx));
    CheckInsideWorld(item, scene.objects.back().mesh);
  }
  CheckWellsOpen(ctx);
  scene.trajectory = ReadTrajectory(root.Required("trajectory"));
  CheckInsideWorld(root.Required("trajectory"), scene.trajectory);
  return scene;
}

bool IsSceneFileName(const std::filesystem::path& p) {
  return p.extension() == ".yaml" || p.extension() == ".yml";
}

}  // namespace

Scene ParseScene(const std::string& yaml_text, const std::filesystem::path& file_name) {
  return ReadScene(YamlNode::Parse(yaml_text, file_name), file_name);
}

Scene LoadSceneFile(const std::filesystem::path& path) {
  return ReadScene(YamlNode::Load(path), path);
}

std::filesystem::path LibraryDir() {
  const char* env = std::getenv("VWC_SCENE_LIBRARY");
  return env != nullptr && *env != '\0' ? std::filesystem::path(env)
                                        : std::filesystem::path(VWC_SCENE_LIBRARY_DIR);
}

std::vector<LibraryEntry> ListLibrary() {
  std::vector<LibraryEntry> entries;
  std::error_code ec;
  for (const auto& f : std::filesystem::directory_iterator(LibraryDir(), ec)) {
    if (!f.is_regular_file() || !IsSceneFileName(f.path())) continue;
    const Scene scene = LoadSceneFile(f.path());
    entries.push_back({f.path().stem().string(), scene.description, f.path()});
  }
  std::sort(entries.begin(), entries.end(),
            [](const LibraryEntry& a, const LibraryEntry& b) { return a.name < b.name; });
  return entries;
}

Scene LoadScene(const std::string& name_or_path) {
  const std::filesystem::path given(name_or_path);
  // a library name is a bare word; anything with a folder or an extension is a file
  const std::filesystem::path in_library = LibraryDir() / (name_or_path + ".yaml");
  std::error_code ec;
  if (!given.has_parent_path() && !IsSceneFileName(given) &&
      std::filesystem::is_regular_file(in_library, ec))
    return LoadSceneFile(in_library);
  if (std::filesystem::exists(given, ec) || IsSceneFileName(given)) return LoadSceneFile(given);
  std::string names;
  for (const LibraryEntry& e : ListLibrary()) names += (names.empty() ? "" : ", ") + e.name;
  throw SceneError(name_or_path + ": no such scene file, and not a library scene (" + names + ")");
}

}  // namespace vwc::scenes
