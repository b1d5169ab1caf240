// How the OSMesa renderer works:
//  1. An undistorted pinhole render covers the whole distorted field of view (the bounding box
//     of every native pixel's PixelRay), at `supersampling` times the native focal length.
//  2. Each render sample stores which triangle it sees (an R32UI target, 0 = nothing); the depth
//     buffer only decides visibility. Closed, outward-wound meshes are drawn with back faces
//     culled (from outside them only front faces can be the nearest); open ones two-sided.
//  3. Every triangle's plane in the camera frame, n . p = d, is written q = n / d: along any
//     camera ray r = (x/z, y/z, 1) the plane lies at 1/z = q . r, with |cos incidence| =
//     |q . r| / (|q| |r|). Each native pixel intersects its own distorted ray with the plane of
//     the triangle it sees, so depth and incidence are exact (planes in double precision), not
//     interpolated. When the 2 x 2 render samples around the ray see one triangle, the pixel
//     sees it; at an edge, the nearest of the samples' triangles that its ray passes through.
#include "renderer/gl_renderer.h"

// Prototypes only for decltype: every entry point is fetched with OSMesaGetProcAddress, so the
// renderer keeps working in processes that also load a window-system libGL (the simulator).
#define GL_GLEXT_PROTOTYPES
#include <GL/osmesa.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <future>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace vwc::renderer {

namespace {

// Depth range of the projection; the ray caster clips to the same range.
constexpr double kNearM = 0.05;
constexpr double kFarM = 50.0;
// Focal length of the undistorted render over the native one. 1.0 keeps >= 99 % of the pixels
// within 2 mm of the ray caster; 1.5 and 2 only sharpen the edges, at 1.5x and 2.4x the time.
constexpr double kDefaultSupersampling = 1.0;
// Render pixels kept around the distorted field of view, so every lookup stays inside.
constexpr int kMarginPx = 2;

// The shaders are two lines each: LLVM's optimisation passes add about 5 ms to the start of every
// renderer (llvmpipe compiles its shader variants at the first draw) and nothing per frame
// (BM_GlRender 0.476 ms with and without them). Kept if the user set GALLIVM_PERF.
[[maybe_unused]] const bool kQuickShaderCompile = ::setenv("GALLIVM_PERF", "no_opt", 0) == 0;

// The GL entry points the renderer uses.
#define VWC_GL_FUNCTIONS(X)    \
  X(glGetError)                \
  X(glViewport)                \
  X(glClear)                   \
  X(glClearBufferuiv)          \
  X(glEnable)                  \
  X(glDisable)                 \
  X(glFrontFace)               \
  X(glCullFace)                \
  X(glDepthFunc)               \
  X(glPixelStorei)             \
  X(glReadBuffer)              \
  X(glReadPixels)              \
  X(glDrawElements)            \
  X(glDrawBuffers)             \
  X(glGenFramebuffers)         \
  X(glBindFramebuffer)         \
  X(glDeleteFramebuffers)      \
  X(glFramebufferRenderbuffer) \
  X(glCheckFramebufferStatus)  \
  X(glGenRenderbuffers)        \
  X(glBindRenderbuffer)        \
  X(glDeleteRenderbuffers)     \
  X(glRenderbufferStorage)     \
  X(glGenVertexArrays)         \
  X(glBindVertexArray)         \
  X(glDeleteVertexArrays)      \
  X(glGenBuffers)              \
  X(glBindBuffer)              \
  X(glDeleteBuffers)           \
  X(glBufferData)              \
  X(glVertexAttribPointer)     \
  X(glEnableVertexAttribArray) \
  X(glCreateShader)            \
  X(glShaderSource)            \
  X(glCompileShader)           \
  X(glGetShaderiv)             \
  X(glGetShaderInfoLog)        \
  X(glDeleteShader)            \
  X(glCreateProgram)           \
  X(glAttachShader)            \
  X(glBindAttribLocation)      \
  X(glBindFragDataLocation)    \
  X(glLinkProgram)             \
  X(glGetProgramiv)            \
  X(glGetProgramInfoLog)       \
  X(glDeleteProgram)           \
  X(glUseProgram)              \
  X(glGetUniformLocation)      \
  X(glUniform1ui)              \
  X(glUniformMatrix4fv)

struct GlApi {
#define VWC_GL_MEMBER(name) decltype(&::name) name = nullptr;
  VWC_GL_FUNCTIONS(VWC_GL_MEMBER)
#undef VWC_GL_MEMBER
};

// Every entry point from OSMesa; throws when one is missing.
GlApi LoadGlApi() {
  GlApi gl;
#define VWC_GL_LOAD(name)                                                     \
  gl.name = reinterpret_cast<decltype(&::name)>(OSMesaGetProcAddress(#name)); \
  if (gl.name == nullptr) throw std::runtime_error("GlRenderer: OSMesa lacks " #name);
  VWC_GL_FUNCTIONS(VWC_GL_LOAD)
#undef VWC_GL_LOAD
  return gl;
}

// Positions only; each fragment writes the 1-based index of its triangle in the renderer's
// triangle table (the draw's first triangle plus gl_PrimitiveID).
constexpr const char* kVertexShader = R"(#version 330 core
in vec3 position_object;
uniform mat4 clip_from_object;
void main() { gl_Position = clip_from_object * vec4(position_object, 1.0); }
)";

constexpr const char* kFragmentShader = R"(#version 330 core
uniform uint first_triangle;
out uint triangle;
void main() { triangle = first_triangle + uint(gl_PrimitiveID); }
)";

// A triangle as the CPU needs it to intersect pixel rays with it.
struct TriangleInfo {
  std::array<Eigen::Vector3d, 3> vertices;  // in its object's frame
  std::uint16_t object_id = 0;
  int body = 0;  // 0: static (world frame), k > 0: moving body k - 1
};

// Indexed geometry for one draw call.
struct MeshData {
  std::vector<float> positions;  // x, y, z per vertex
  std::vector<GLuint> indices;   // three per triangle
};

bool IsDegenerate(const scenes::TriangleMesh& mesh, const Eigen::Vector3i& tri) {
  const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>();
  const Eigen::Vector3d b = mesh.vertices[tri[1]].cast<double>();
  const Eigen::Vector3d c = mesh.vertices[tri[2]].cast<double>();
  return (b - a).cross(c - a).norm() == 0.0;
}

// Appends a mesh, dropping degenerate triangles (no area, never hit; the ray caster agrees).
void AppendMesh(const scenes::SceneObject& object, int body, MeshData& data,
                std::vector<TriangleInfo>& table) {
  const auto first_vertex = GLuint(data.positions.size() / 3);
  for (const Eigen::Vector3f& p : object.mesh.vertices)
    data.positions.insert(data.positions.end(), {p.x(), p.y(), p.z()});
  for (const Eigen::Vector3i& tri : object.mesh.triangles) {
    if (IsDegenerate(object.mesh, tri)) continue;
    for (int k = 0; k < 3; ++k) data.indices.push_back(first_vertex + GLuint(tri[k]));
    table.push_back(
        {{object.mesh.vertices[tri[0]].cast<double>(), object.mesh.vertices[tri[1]].cast<double>(),
          object.mesh.vertices[tri[2]].cast<double>()},
         object.id,
         body});
  }
}

// A closed mesh wound counter-clockwise from outside: from outside it (and outside every closed
// part of it) only front faces are ever the nearest, so its back faces can be culled. Open or
// inconsistently wound meshes are drawn two-sided, as the ray caster sees them. (A camera inside
// a closed body sees through it, where the ray caster sees its inside.)
bool IsClosedOutward(const scenes::TriangleMesh& mesh) {
  // vertices welded by exact position, so that split vertices still close the mesh
  std::map<std::array<float, 3>, int> welded;
  std::vector<int> weld(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3f& p = mesh.vertices[i];
    weld[i] = welded.try_emplace({p.x(), p.y(), p.z()}, int(welded.size())).first->second;
  }
  // every directed edge once, and its reverse once
  std::map<std::pair<int, int>, int> edges;
  double volume6 = 0;  // six times the signed volume, > 0 when wound outward
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    if (IsDegenerate(mesh, tri)) continue;
    for (int k = 0; k < 3; ++k) ++edges[{weld[tri[k]], weld[tri[(k + 1) % 3]]}];
    volume6 += mesh.vertices[tri[0]].cast<double>().dot(
        mesh.vertices[tri[1]].cast<double>().cross(mesh.vertices[tri[2]].cast<double>()));
  }
  for (const auto& [edge, count] : edges) {
    const auto reverse = edges.find({edge.second, edge.first});
    if (count != 1 || reverse == edges.end() || reverse->second != 1) return false;
  }
  return !edges.empty() && volume6 > 0;
}

// The undistorted pinhole render that covers the distorted field of view.
struct RenderLayout {
  int width_px = 0, height_px = 0;
  double fx_px = 0, fy_px = 0, cx_px = 0, cy_px = 0;  // pixel centres at integers
};

// Bounding box of the native pixels' rays, at `supersampling` times the native focal length.
RenderLayout MakeLayout(const core::Intrinsics& K, const std::vector<Eigen::Vector3d>& rays,
                        double supersampling) {
  Eigen::AlignedBox2d box;
  for (const Eigen::Vector3d& r : rays) box.extend(r.head<2>());
  RenderLayout layout;
  layout.fx_px = supersampling * K.fx_px;
  layout.fy_px = supersampling * K.fy_px;
  layout.cx_px = kMarginPx - box.min().x() * layout.fx_px;
  layout.cy_px = kMarginPx - box.min().y() * layout.fy_px;
  layout.width_px = int(std::ceil(box.sizes().x() * layout.fx_px)) + 2 * kMarginPx + 1;
  layout.height_px = int(std::ceil(box.sizes().y() * layout.fy_px)) + 2 * kMarginPx + 1;
  return layout;
}

// Camera frame (x right, y down, z forward) to clip space. Window row j is render row j from
// the top, so glReadPixels returns the rows top first (the flip reverses the winding on screen).
Eigen::Matrix4d ClipFromCamera(const RenderLayout& l) {
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  // window x = fx X/Z + cx + 0.5 (pixel i covers [i, i + 1)), as normalised device coordinates
  P(0, 0) = 2.0 * l.fx_px / l.width_px;
  P(0, 2) = (2.0 * l.cx_px + 1.0) / l.width_px - 1.0;
  P(1, 1) = 2.0 * l.fy_px / l.height_px;
  P(1, 2) = (2.0 * l.cy_px + 1.0) / l.height_px - 1.0;
  // z from [near, far] to [-1, 1], w = Z
  P(2, 2) = (kFarM + kNearM) / (kFarM - kNearM);
  P(2, 3) = -2.0 * kFarM * kNearM / (kFarM - kNearM);
  P(3, 2) = 1.0;
  return P;
}

// Where a native pixel looks in the render: the 2 x 2 samples around its ray, and the ray.
struct Lookup {
  std::uint32_t cell = 0;      // row-major index of the cell's top left sample
  std::uint8_t nearest = 0;    // the nearest of the four: bit 0 right, bit 1 below
  float ray_x = 0, ray_y = 0;  // PixelRay (x/z, y/z, 1) of the native pixel
  float ray_norm = 1;
};

std::vector<Lookup> MakeLookups(const std::vector<Eigen::Vector3d>& rays, const RenderLayout& l) {
  std::vector<Lookup> lookups;
  lookups.reserve(rays.size());
  for (const Eigen::Vector3d& r : rays) {
    // the ray's position in the undistorted render, and the cell of samples around it
    const double x = l.fx_px * r.x() + l.cx_px, y = l.fy_px * r.y() + l.cy_px;
    const double i = std::floor(x), j = std::floor(y);
    const int nearest = (x - i >= 0.5 ? 1 : 0) + (y - j >= 0.5 ? 2 : 0);
    lookups.push_back({std::uint32_t(j * l.width_px + i), std::uint8_t(nearest), float(r.x()),
                       float(r.y()), float(r.norm())});
  }
  return lookups;
}

// PixelRay of every native pixel, row-major.
std::vector<Eigen::Vector3d> NativeRays(const core::Intrinsics& K) {
  std::vector<Eigen::Vector3d> rays;
  rays.reserve(std::size_t(K.width_px) * K.height_px);
  for (int v = 0; v < K.height_px; ++v)
    for (int u = 0; u < K.width_px; ++u) rays.push_back(core::PixelRay(K, Eigen::Vector2d(u, v)));
  return rays;
}

// A triangle in the camera frame of the current frame, as pixel rays r = (x, y, 1) meet it.
struct CameraTriangle {
  Eigen::Vector3f q;                     // its plane n . p = d as q = n / d: 1/z = q . r
  float q_norm = 0;                      // |q|: |cos incidence| = |q . r| / (|q| |r|)
  std::array<Eigen::Vector3f, 3> edges;  // a x b, b x c, c x a: r passes inside when their
                                         // dot products with r share a sign

  float InverseDepth(const Eigen::Vector3f& r) const { return q.dot(r); }
  bool Contains(const Eigen::Vector3f& r) const {
    const float d0 = edges[0].dot(r), d1 = edges[1].dot(r), d2 = edges[2].dot(r);
    return (d0 >= 0 && d1 >= 0 && d2 >= 0) || (d0 <= 0 && d1 <= 0 && d2 <= 0);
  }
};

CameraTriangle ToCamera(const TriangleInfo& tri, const Eigen::Isometry3d& T_camera_object) {
  const Eigen::Vector3d a = T_camera_object * tri.vertices[0];
  const Eigen::Vector3d b = T_camera_object * tri.vertices[1];
  const Eigen::Vector3d c = T_camera_object * tri.vertices[2];
  // the plane through a with the face normal
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const Eigen::Vector3d q = n / n.dot(a);
  return {q.cast<float>(),
          float(q.norm()),
          {a.cross(b).cast<float>(), b.cross(c).cast<float>(), c.cross(a).cast<float>()}};
}

// An uploaded draw: vertex array, buffers, its first row in the triangle table (1-based), and
// whether its back faces are culled (IsClosedOutward).
struct MeshBuffer {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei index_count = 0;
  GLuint first_triangle = 1;
  bool cull_back_faces = false;
};

// A moving body: its mesh in the body frame and its path.
struct MovingBody {
  MeshBuffer buffer;
  scenes::Motion motion;
};

}  // namespace

struct GlRenderer::Impl {
  OSMesaContext context = nullptr;
  std::array<unsigned char, 4> window{};  // the 1 x 1 default framebuffer OSMesa requires
  GlApi gl;
  RenderLayout layout;
  Eigen::Matrix4d clip_from_camera;
  std::vector<Lookup> lookups;
  int width_px = 0, height_px = 0;
  GLuint program = 0, fbo = 0, colour_rb = 0, depth_rb = 0;
  GLint clip_from_object_loc = -1, first_triangle_loc = -1;
  std::array<MeshBuffer, 2> static_meshes;  // closed (culled) and open (two-sided) objects
  std::vector<MovingBody> moving;
  std::vector<TriangleInfo> triangles;  // row k - 1 is triangle k of the render
  // per frame: the render, the bodies' poses, and the triangles in the camera frame, each
  // computed when a pixel first sees it
  std::vector<GLuint> readback;
  std::vector<Eigen::Isometry3d> T_camera_body;  // [0] static geometry, [k] moving body k - 1
  std::vector<CameraTriangle> camera_triangles;
  std::vector<std::uint64_t> camera_frame;  // the frame each camera triangle was computed for
  std::uint64_t frame = 0;

  Impl(const scenes::Scene& scene, const core::Intrinsics& K, double supersampling);
  ~Impl() { Release(); }
  void Release();
  void MakeCurrent();
  void CreateContext();
  GLuint CompileShader(GLenum type, const char* source);
  void CreateProgram();
  void CreateFramebuffer();
  MeshBuffer Upload(const MeshData& data, GLuint first_triangle, bool cull_back_faces);
  void UploadScene(const scenes::Scene& scene);
  void Draw(const MeshBuffer& mesh, const Eigen::Isometry3d& T_camera_object);
  const CameraTriangle& InCamera(GLuint triangle);
  GLuint VisibleTriangle(const Lookup& l, const Eigen::Vector3f& ray);
  DepthImage Resample();
  DepthImage Render(const Eigen::Isometry3d& T_world_camera, double t_s);
};

GlRenderer::Impl::Impl(const scenes::Scene& scene, const core::Intrinsics& K, double supersampling)
    : width_px(K.width_px), height_px(K.height_px) {
  // the render that covers the distorted view, and where each native pixel looks in it: on a
  // second thread while the context starts and its program compiles (llvmpipe's JIT)
  std::future<void> tables = std::async(std::launch::async, [&] {
    const std::vector<Eigen::Vector3d> rays = NativeRays(K);
    layout = MakeLayout(K, rays, supersampling);
    clip_from_camera = ClipFromCamera(layout);
    lookups = MakeLookups(rays, layout);
    readback.resize(std::size_t(layout.width_px) * layout.height_px);
  });
  try {
    // the context, the pipeline and the geometry
    CreateContext();
    CreateProgram();
    tables.get();
    CreateFramebuffer();
    UploadScene(scene);
    if (const GLenum error = gl.glGetError(); error != GL_NO_ERROR)
      throw std::runtime_error("GlRenderer: GL error " + std::to_string(error) + " in setup");
    // the constructing thread lets go of the context: Render makes it current where it runs
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  } catch (...) {
    // a half-built renderer releases its context before the exception leaves
    Release();
    throw;
  }
}

void GlRenderer::Impl::Release() {
  if (context == nullptr) return;
  // the GL objects belong to this context: make it current to delete them (names 0 are ignored)
  OSMesaMakeCurrent(context, window.data(), GL_UNSIGNED_BYTE, 1, 1);
  if (gl.glDeleteBuffers != nullptr) {
    const auto delete_mesh = [&](MeshBuffer& mesh) {
      gl.glDeleteBuffers(1, &mesh.vbo);
      gl.glDeleteBuffers(1, &mesh.ibo);
      gl.glDeleteVertexArrays(1, &mesh.vao);
    };
    for (MovingBody& body : moving) delete_mesh(body.buffer);
    for (MeshBuffer& mesh : static_meshes) delete_mesh(mesh);
    gl.glDeleteRenderbuffers(1, &colour_rb);
    gl.glDeleteRenderbuffers(1, &depth_rb);
    gl.glDeleteFramebuffers(1, &fbo);
    gl.glDeleteProgram(program);
  }
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(context);
  context = nullptr;
}

void GlRenderer::Impl::MakeCurrent() {
  if (!OSMesaMakeCurrent(context, window.data(), GL_UNSIGNED_BYTE, 1, 1))
    throw std::runtime_error("GlRenderer: OSMesaMakeCurrent failed");
}

void GlRenderer::Impl::CreateContext() {
  // an OpenGL 3.3 core profile; the colour buffer of the context itself is never used
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (context == nullptr)
    throw std::runtime_error(
        "GlRenderer: OSMesaCreateContextAttribs could not create an OpenGL 3.3 core profile "
        "context (is Mesa's libOSMesa with llvmpipe installed?)");
  MakeCurrent();
  gl = LoadGlApi();
}

GLuint GlRenderer::Impl::CompileShader(GLenum type, const char* source) {
  const GLuint shader = gl.glCreateShader(type);
  gl.glShaderSource(shader, 1, &source, nullptr);
  gl.glCompileShader(shader);
  GLint ok = GL_FALSE;
  gl.glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return shader;
  // the compiler's log in the message
  std::array<char, 2048> log{};
  gl.glGetShaderInfoLog(shader, GLsizei(log.size()), nullptr, log.data());
  gl.glDeleteShader(shader);
  throw std::runtime_error(std::string("GlRenderer: shader does not compile: ") + log.data());
}

void GlRenderer::Impl::CreateProgram() {
  const GLuint vertex = CompileShader(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fragment = CompileShader(GL_FRAGMENT_SHADER, kFragmentShader);
  program = gl.glCreateProgram();
  gl.glAttachShader(program, vertex);
  gl.glAttachShader(program, fragment);
  // the one attribute and the one colour output
  gl.glBindAttribLocation(program, 0, "position_object");
  gl.glBindFragDataLocation(program, 0, "triangle");
  gl.glLinkProgram(program);
  gl.glDeleteShader(vertex);
  gl.glDeleteShader(fragment);
  GLint ok = GL_FALSE;
  gl.glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    std::array<char, 2048> log{};
    gl.glGetProgramInfoLog(program, GLsizei(log.size()), nullptr, log.data());
    throw std::runtime_error(std::string("GlRenderer: program does not link: ") + log.data());
  }
  gl.glUseProgram(program);
  clip_from_object_loc = gl.glGetUniformLocation(program, "clip_from_object");
  first_triangle_loc = gl.glGetUniformLocation(program, "first_triangle");
}

void GlRenderer::Impl::CreateFramebuffer() {
  // triangle index colour and a depth buffer for visibility only
  gl.glGenRenderbuffers(1, &colour_rb);
  gl.glBindRenderbuffer(GL_RENDERBUFFER, colour_rb);
  gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_R32UI, layout.width_px, layout.height_px);
  gl.glGenRenderbuffers(1, &depth_rb);
  gl.glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
  gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, layout.width_px,
                           layout.height_px);
  gl.glGenFramebuffers(1, &fbo);
  gl.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb);
  gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
  if (gl.glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("GlRenderer: the R32UI + depth framebuffer is incomplete");
  const GLenum draw_buffer = GL_COLOR_ATTACHMENT0;
  gl.glDrawBuffers(1, &draw_buffer);
  gl.glReadBuffer(GL_COLOR_ATTACHMENT0);
  // fixed state: depth test, tightly packed rows; the row flip of ClipFromCamera turns
  // counter-clockwise from outside into clockwise on the window
  gl.glEnable(GL_DEPTH_TEST);
  gl.glDepthFunc(GL_LESS);
  gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.glFrontFace(GL_CW);
  gl.glCullFace(GL_BACK);
}

MeshBuffer GlRenderer::Impl::Upload(const MeshData& data, GLuint first_triangle,
                                    bool cull_back_faces) {
  MeshBuffer mesh;
  mesh.index_count = GLsizei(data.indices.size());
  mesh.first_triangle = first_triangle;
  mesh.cull_back_faces = cull_back_faces;
  gl.glGenVertexArrays(1, &mesh.vao);
  gl.glBindVertexArray(mesh.vao);
  // positions at attribute 0, and the triangles' indices
  gl.glGenBuffers(1, &mesh.vbo);
  gl.glBindBuffer(GL_ARRAY_BUFFER, mesh.vbo);
  gl.glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.positions.size() * sizeof(float)),
                  data.positions.data(), GL_STATIC_DRAW);
  gl.glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  gl.glEnableVertexAttribArray(0);
  gl.glGenBuffers(1, &mesh.ibo);
  gl.glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh.ibo);
  gl.glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(data.indices.size() * sizeof(GLuint)),
                  data.indices.data(), GL_STATIC_DRAW);
  return mesh;
}

void GlRenderer::Impl::UploadScene(const scenes::Scene& scene) {
  // the static objects in the world frame: the closed ones in one draw call, the open ones in
  // another
  for (const bool closed : {true, false}) {
    const auto first_triangle = GLuint(triangles.size() + 1);
    MeshData data;
    for (const scenes::SceneObject& object : scene.objects)
      if (object.motion.IsStatic() && IsClosedOutward(object.mesh) == closed)
        AppendMesh(object, 0, data, triangles);
    static_meshes[closed ? 0 : 1] = Upload(data, first_triangle, closed);
  }
  // each moving body in its own buffer, in its body frame
  for (const scenes::SceneObject& object : scene.objects) {
    if (object.motion.IsStatic()) continue;
    const auto first_triangle = GLuint(triangles.size() + 1);
    MeshData body;
    AppendMesh(object, int(moving.size()) + 1, body, triangles);
    moving.push_back({Upload(body, first_triangle, IsClosedOutward(object.mesh)), object.motion});
  }
  camera_triangles.resize(triangles.size());
  camera_frame.assign(triangles.size(), 0);
  T_camera_body.resize(moving.size() + 1);
}

void GlRenderer::Impl::Draw(const MeshBuffer& mesh, const Eigen::Isometry3d& T_camera_object) {
  if (mesh.index_count == 0) return;
  if (mesh.cull_back_faces)
    gl.glEnable(GL_CULL_FACE);
  else
    gl.glDisable(GL_CULL_FACE);
  // the model-view-projection in double, rounded once
  const Eigen::Matrix4f clip_from_object =
      (clip_from_camera * T_camera_object.matrix()).cast<float>();
  gl.glUniformMatrix4fv(clip_from_object_loc, 1, GL_FALSE, clip_from_object.data());
  gl.glUniform1ui(first_triangle_loc, mesh.first_triangle);
  gl.glBindVertexArray(mesh.vao);
  gl.glDrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr);
}

const CameraTriangle& GlRenderer::Impl::InCamera(GLuint triangle) {
  // computed once per frame, only for the triangles some pixel sees
  const std::size_t row = triangle - 1;
  if (camera_frame[row] != frame) {
    const TriangleInfo& info = triangles[row];
    camera_triangles[row] = ToCamera(info, T_camera_body[std::size_t(info.body)]);
    camera_frame[row] = frame;
  }
  return camera_triangles[row];
}

GLuint GlRenderer::Impl::VisibleTriangle(const Lookup& l, const Eigen::Vector3f& ray) {
  const GLuint* top = &readback[l.cell];
  const std::array<GLuint, 4> cell = {top[0], top[1], top[layout.width_px],
                                      top[layout.width_px + 1]};
  // inside a triangle: the four samples agree
  if (cell[0] == cell[1] && cell[0] == cell[2] && cell[0] == cell[3]) return cell[0];
  // at an edge: the nearest of the cell's triangles that the pixel's own ray passes through
  GLuint best = 0;
  float best_inverse_z = 0;
  bool background = false;
  for (const GLuint triangle : cell) {
    background |= triangle == 0;
    if (triangle == 0 || triangle == best) continue;
    const CameraTriangle& t = InCamera(triangle);
    const float inverse_z = t.InverseDepth(ray);
    if (inverse_z > best_inverse_z && t.Contains(ray)) best = triangle, best_inverse_z = inverse_z;
  }
  // through none of them: empty if the cell sees background, else the nearest sample's
  return best != 0 || background ? best : cell[l.nearest];
}

DepthImage GlRenderer::Impl::Resample() {
  DepthImage image(width_px, height_px);
  for (std::size_t i = 0; i < lookups.size(); ++i) {
    // the triangle this native pixel sees
    const Lookup& l = lookups[i];
    const Eigen::Vector3f ray(l.ray_x, l.ray_y, 1.0f);
    const GLuint triangle = VisibleTriangle(l, ray);
    if (triangle == 0 || triangle > triangles.size()) continue;
    // its plane along the pixel's ray: 1/z = q . r
    const CameraTriangle& t = InCamera(triangle);
    const float inverse_z = t.InverseDepth(ray);
    if (!(inverse_z > 0.0f) || !std::isfinite(inverse_z)) continue;
    image.z_m[i] = 1.0f / inverse_z;
    // |cos| between ray and normal: |q . r| / (|q| |r|)
    image.cos_incidence[i] = std::min(1.0f, inverse_z / (t.q_norm * l.ray_norm));
    image.object_id[i] = triangles[triangle - 1].object_id;
  }
  return image;
}

DepthImage GlRenderer::Impl::Render(const Eigen::Isometry3d& T_world_camera, double t_s) {
  // this renderer's context and framebuffer, cleared to "no triangle"
  MakeCurrent();
  gl.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  gl.glViewport(0, 0, layout.width_px, layout.height_px);
  const std::array<GLuint, 4> no_triangle{};
  gl.glClearBufferuiv(GL_COLOR, 0, no_triangle.data());
  gl.glClear(GL_DEPTH_BUFFER_BIT);
  // static geometry is in the world frame; moving bodies are placed at t
  T_camera_body[0] = T_world_camera.inverse();
  for (const MeshBuffer& mesh : static_meshes) Draw(mesh, T_camera_body[0]);
  for (std::size_t k = 0; k < moving.size(); ++k) {
    T_camera_body[k + 1] = T_camera_body[0] * moving[k].motion.PoseAt(t_s);
    Draw(moving[k].buffer, T_camera_body[k + 1]);
  }
  // one read-back (it waits for the rasteriser), then every native pixel from its sample
  gl.glReadPixels(0, 0, layout.width_px, layout.height_px, GL_RED_INTEGER, GL_UNSIGNED_INT,
                  readback.data());
  ++frame;
  return Resample();
}

GlRenderer::GlRenderer(const scenes::Scene& scene, const SensorProfile& profile)
    : impl_(std::make_unique<Impl>(scene, profile.intrinsics, kDefaultSupersampling)) {}

GlRenderer::~GlRenderer() = default;

DepthImage GlRenderer::Render(const Eigen::Isometry3d& T_world_camera, double t_s) {
  return impl_->Render(T_world_camera, t_s);
}

}  // namespace vwc::renderer
