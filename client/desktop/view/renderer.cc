#include "client/desktop/view/renderer.h"

#include <QOpenGLContext>
#include <algorithm>
#include <cmath>
#include <string>

#include "client/desktop/model/document_model.h"

namespace skeletonlab::desktop {

namespace {

#ifndef GL_PROGRAM_POINT_SIZE
#define GL_PROGRAM_POINT_SIZE 0x8642
#endif
#ifndef GL_POINT_SPRITE
#define GL_POINT_SPRITE 0x8861
#endif

// Attribute locations shared by the programs that read the node buffer.
constexpr GLuint kPos = 0, kRadius = 1, kKind = 2, kMoving = 3, kCorner = 4, kNormal = 5, kType = 6,
                 kLocked = 7;

// The node colour of the programs that colour nodes: by kind (u_colors) or
// by SWC type (u_type_colors; types past the table share its custom colours
// as TypeColorIndex() does).
const char* kColorGlsl = R"(
uniform vec3 u_colors[5];
uniform vec3 u_type_colors[32];
uniform int u_color_by;
vec3 NodeColor(float kind, float type) {
  if (u_color_by == 1) {
    int t = int(type + 0.5);
    if (t >= 32) t = 7 + (t - 7) % 25;
    return u_type_colors[t];
  }
  return u_colors[int(kind + 0.5)];
}
)";

const char* kNodeVertex = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in float a_radius;
layout(location = 2) in float a_kind;
layout(location = 3) in float a_moving;
layout(location = 6) in float a_type;
layout(location = 7) in float a_locked;
uniform mat4 u_view_projection;
uniform mat4 u_preview;
// Marker sizes (Renderer::MarkerPixels): pixels per model unit at depth 1,
// the bounds in pixels, the typical link and the fractions of it that ends
// and joints may take, and what rings add.
uniform float u_pixels_per_unit;
uniform float u_min_pixels;
uniform float u_max_pixels;
uniform float u_joint_min_pixels;
uniform float u_link;  // the typical link, model units (0: no cap)
uniform float u_end_fill;
uniform float u_joint_fill;
uniform float u_size_add;
uniform int u_hide_crowded_joints;
uniform float u_joint_scale;
uniform int u_uniform_color;
uniform vec4 u_color;
uniform float u_shade;
out vec4 v_color;
flat out float v_locked;
flat out float v_type;
void main() {
  v_locked = a_locked;
  v_type = a_type;
  if (a_kind < -0.5) {
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
    gl_PointSize = 1.0;
    v_color = vec4(0.0);
    return;
  }
  bool joint = a_kind > 1.5 && a_kind < 2.5;
  if (joint && u_joint_scale <= 0.0) {
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
    gl_PointSize = 1.0;
    v_color = vec4(0.0);
    return;
  }
  vec4 p = vec4(a_pos, 1.0);
  if (a_moving > 0.5) p = u_preview * p;
  gl_Position = u_view_projection * p;
  // The ball's width on screen within the bounds, no wider than the typical
  // link there. Joints are drawn smaller: the eye finds ends, branchings and
  // articulations first (and locked nodes, whose square needs the room).
  // A joint whose links are shorter on screen than its smallest marker is
  // left to its links (a neuron seen whole: its branches read as lines,
  // with the ends and branchings as dots); a ring around one still shows.
  float ppu = u_pixels_per_unit / max(gl_Position.w, 1e-9);
  float link = u_link * ppu;
  float size = clamp(2.0 * a_radius * ppu, u_min_pixels, u_max_pixels);
  if (joint && a_locked < 0.5) {
    size *= u_joint_scale;
    if (link > 0.0) {
      if (u_hide_crowded_joints != 0 && u_joint_fill * link < u_joint_min_pixels) {
        gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
        gl_PointSize = 1.0;
        v_color = vec4(0.0);
        return;
      }
      size = min(size, u_joint_fill * link);
    }
    size = max(size, u_joint_min_pixels);
  } else if (link > 0.0) {
    size = min(size, max(u_min_pixels, u_end_fill * link));
  }
  gl_PointSize = size + u_size_add;
  v_color = u_uniform_color != 0 ? u_color : vec4(NodeColor(a_kind, a_type) * u_shade, 1.0);
}
)";

// Point sprites: a shaded sphere, or a square in a dark frame for a locked
// node.
const char* kNodeFragment = R"(#version 330
in vec4 v_color;
flat in float v_locked;
out vec4 frag_color;
void main() {
  vec2 c = gl_PointCoord * 2.0 - 1.0;
  float r2 = dot(c, c);
  if (v_locked > 0.5) {
    // Locked: a square (the eye tells it from the round nodes at once) in a
    // dark frame.
    float m = max(abs(c.x), abs(c.y));
    if (m > 0.88) discard;
    vec3 rgb = m > 0.6 ? vec3(0.10, 0.10, 0.13) : v_color.rgb;
    frag_color = vec4(rgb, 1.0);
    return;
  }
  if (r2 > 1.0) discard;
  vec3 n = vec3(c.x, -c.y, sqrt(1.0 - r2));
  float d = max(dot(n, normalize(vec3(-0.35, 0.45, 0.82))), 0.0);
  vec3 rgb = v_color.rgb * (0.42 + 0.58 * d) + vec3(0.28) * pow(d, 20.0);
  // A dark rim keeps neighbouring nodes apart.
  rgb *= mix(1.0, 0.55, smoothstep(0.72, 1.0, r2));
  frag_color = vec4(rgb, 1.0);
}
)";

// Rings around selected nodes (u_style 0), discs behind reviewed nodes (1)
// and dashed rings around stale marks (2). A soma's node lies inside its
// ball: its ring is drawn in front of everything (a reviewed soma gets a
// ring, its disc would hide inside the ball).
const char* kRingFragment = R"(#version 330
in vec4 v_color;
flat in float v_type;
uniform int u_style;
out vec4 frag_color;
void main() {
  vec2 c = gl_PointCoord * 2.0 - 1.0;
  float r2 = dot(c, c);
  if (r2 > 1.0) discard;
  bool soma = v_type > 0.5 && v_type < 1.5;
  if (u_style == 2) {
    // Ten dashes round the ring.
    if (r2 < 0.5 || fract(atan(c.y, c.x) * 1.5915494) > 0.55) discard;
  } else if (u_style == 0 || soma) {
    if (r2 < 0.42) discard;
  }
  gl_FragDepth = soma ? 0.0 : gl_FragCoord.z;
  frag_color = v_color;
}
)";

const char* kLineFragment = R"(#version 330
in vec4 v_color;
out vec4 frag_color;
void main() { frag_color = v_color; }
)";

const char* kBallVertex = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in float a_radius;
layout(location = 2) in float a_kind;
layout(location = 3) in float a_moving;
layout(location = 4) in vec2 a_corner;
layout(location = 6) in float a_type;
uniform mat4 u_view;
uniform mat4 u_projection;
uniform mat4 u_preview;
out vec2 v_uv;
out vec3 v_color;
void main() {
  if (a_kind < -0.5 || a_radius <= 0.0) {
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
    v_uv = vec2(2.0);
    v_color = vec3(0.0);
    return;
  }
  vec4 p = vec4(a_pos, 1.0);
  if (a_moving > 0.5) p = u_preview * p;
  vec4 c = u_view * p;
  c.xy += a_corner * a_radius;
  gl_Position = u_projection * c;
  v_uv = a_corner;
  v_color = NodeColor(a_kind, a_type);
}
)";

const char* kBallFragment = R"(#version 330
in vec2 v_uv;
in vec3 v_color;
uniform float u_alpha;
out vec4 frag_color;
void main() {
  float r2 = dot(v_uv, v_uv);
  if (r2 > 1.0) discard;
  float z = sqrt(1.0 - r2);
  float d = max(dot(vec3(v_uv.x, v_uv.y, z), normalize(vec3(-0.35, 0.45, 0.82))), 0.0);
  vec3 rgb = mix(vec3(0.85), v_color, 0.55) * (0.55 + 0.45 * d);
  // Stronger at the silhouette, like a glass sphere.
  float a = u_alpha * (0.55 + 0.9 * (1.0 - z));
  frag_color = vec4(rgb, clamp(a, 0.0, 1.0));
}
)";

// Somas (type 1): an opaque shaded sphere of the node's radius, outlined, and
// never smaller on screen than u_min_pixels (readable at any zoom): a
// camera-facing quad whose fragments take the sphere's own depth, so that
// what lies inside the ball (its nodes, the neurites' first nodes) is hidden
// and what lies in front of it stays in front.
const char* kSomaVertex = R"(#version 330
layout(location = 0) in vec3 a_pos;
layout(location = 1) in float a_radius;
layout(location = 2) in float a_kind;
layout(location = 3) in float a_moving;
layout(location = 4) in vec2 a_corner;
layout(location = 6) in float a_type;
uniform mat4 u_view;
uniform mat4 u_projection;
uniform mat4 u_preview;
uniform float u_min_pixels;
uniform float u_viewport_height;
out vec2 v_uv;
out float v_edge;
flat out vec3 v_center;
flat out float v_radius;
void main() {
  v_center = vec3(0.0);
  v_radius = 0.0;
  if (a_kind < -0.5 || a_type < 0.5 || a_type > 1.5) {
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
    v_uv = vec2(2.0);
    v_edge = 0.0;
    return;
  }
  vec4 p = vec4(a_pos, 1.0);
  if (a_moving > 0.5) p = u_preview * p;
  vec4 c = u_view * p;
  float w = max(-c.z, 1e-6);
  float px_per_unit = u_projection[1][1] * 0.5 * u_viewport_height / w;
  float r = max(a_radius, u_min_pixels / px_per_unit);
  v_center = c.xyz;
  v_radius = r;
  c.xy += a_corner * r;
  c.z += r;  // the quad in front of the ball: its fragments set their own depth
  gl_Position = u_projection * c;
  v_uv = a_corner;
  v_edge = 1.6 / max(r * px_per_unit, 1.0);
}
)";

const char* kSomaFragment = R"(#version 330
in vec2 v_uv;
in float v_edge;
flat in vec3 v_center;
flat in float v_radius;
uniform mat4 u_projection;
uniform vec3 u_color;
out vec4 frag_color;
void main() {
  float r2 = dot(v_uv, v_uv);
  if (r2 > 1.0) discard;
  float z = sqrt(1.0 - r2);
  vec4 clip = u_projection * vec4(v_center + vec3(v_uv, z) * v_radius, 1.0);
  gl_FragDepth = clamp(clip.z / clip.w * 0.5 + 0.5, 0.0, 1.0);
  float d = max(dot(vec3(v_uv.x, v_uv.y, z), normalize(vec3(-0.35, 0.45, 0.82))), 0.0);
  vec3 rgb = u_color * (0.55 + 0.75 * d) + vec3(0.45) * pow(d, 24.0);
  if (sqrt(r2) > 1.0 - v_edge) rgb = u_color * 0.35;
  frag_color = vec4(rgb, 1.0);
}
)";

const char* kMeshVertex = R"(#version 330
layout(location = 0) in vec3 a_pos;
layout(location = 5) in vec3 a_normal;
uniform mat4 u_view_projection;
uniform mat4 u_view;
out vec3 v_normal;
void main() {
  gl_Position = u_view_projection * vec4(a_pos, 1.0);
  v_normal = mat3(u_view) * a_normal;
}
)";

const char* kMeshFragment = R"(#version 330
in vec3 v_normal;
uniform vec4 u_color;
uniform int u_lit;
out vec4 frag_color;
void main() {
  if (u_lit == 0) {
    frag_color = u_color;
    return;
  }
  vec3 n = normalize(v_normal);
  float d = abs(n.z);
  vec3 rgb = u_color.rgb * (0.45 + 0.55 * d);
  frag_color = vec4(rgb, u_color.a * (1.15 - 0.5 * d));
}
)";

// The mesh outline: the mesh's back faces drawn with every vertex pushed out
// along its normal as seen on screen by u_expand pixels (an "inverted hull":
// its silhouette is that many pixels wider all round, however thin the mesh
// is on screen), in the outline colour, then its front faces as they are in
// the fill colour; what stays of the first is a band of u_expand pixels
// around the mesh's outline. Both opaque colours, already blended with the
// background: overlapping faces do not darken.
const char* kHullVertex = R"(#version 330
layout(location = 0) in vec3 a_pos;
layout(location = 5) in vec3 a_normal;
uniform mat4 u_view_projection;
uniform vec2 u_clip_per_pixel;
uniform float u_expand;
void main() {
  vec4 c = u_view_projection * vec4(a_pos, 1.0);
  if (u_expand != 0.0) {
    vec4 n = u_view_projection * vec4(a_normal, 0.0);
    // Where the normal points on screen: the derivative of c.xy / c.w along
    // it (times c.w squared).
    vec2 d = (n.xy * c.w - c.xy * n.w) / max(u_clip_per_pixel, vec2(1e-9));
    float len = length(d);
    if (len > 1e-9 && c.w > 0.0) c.xy += d / len * u_clip_per_pixel * u_expand * c.w;
  }
  gl_Position = c;
}
)";

const char* kHullFragment = R"(#version 330
uniform vec4 u_color;
out vec4 frag_color;
void main() { frag_color = u_color; }
)";

// A vertex shader that colours nodes: the version line, the colour
// functions, then its body.
std::string WithColors(const char* body) {
  return std::string("#version 330\n") + kColorGlsl + body;
}

std::unique_ptr<QOpenGLShaderProgram> Build(const std::string& vs, const char* fs, QString* error) {
  auto p = std::make_unique<QOpenGLShaderProgram>();
  if (!p->addShaderFromSourceCode(QOpenGLShader::Vertex, vs.c_str()) ||
      !p->addShaderFromSourceCode(QOpenGLShader::Fragment, fs) || !p->link()) {
    if (error) *error = p->log();
    return nullptr;
  }
  return p;
}

QVector3D Rgb(const QColor& c) { return QVector3D(c.redF(), c.greenF(), c.blueF()); }

// The colour tables and the choice between them.
void SetNodeColors(QOpenGLShaderProgram* p, bool by_type) {
  QVector3D colors[kNodeKindCount];
  for (int k = 0; k < kNodeKindCount; ++k) colors[k] = Rgb(KindColors()[k]);
  p->setUniformValueArray("u_colors", colors, kNodeKindCount);
  QVector3D types[kTypeColorCount];
  for (int t = 0; t < kTypeColorCount; ++t) types[t] = Rgb(TypeColor(std::uint32_t(t)));
  p->setUniformValueArray("u_type_colors", types, kTypeColorCount);
  p->setUniformValue("u_color_by", by_type ? 1 : 0);
}

// Sorted indices into ranges [first, last], joining gaps of up to `gap`.
std::vector<std::pair<std::uint32_t, std::uint32_t>> Ranges(std::vector<std::uint32_t> v,
                                                            std::uint32_t gap) {
  std::sort(v.begin(), v.end());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::uint32_t i : v) {
    if (!out.empty() && i <= out.back().second + gap)
      out.back().second = std::max(out.back().second, i);
    else
      out.push_back({i, i});
  }
  return out;
}

}  // namespace

int TypeColorIndex(std::uint32_t type) {
  return type < std::uint32_t(kTypeColorCount) ? int(type)
                                               : 7 + int((type - 7) % (kTypeColorCount - 7));
}

const QColor& TypeColor(std::uint32_t type) {
  static const std::array<QColor, kTypeColorCount> kColors = [] {
    std::array<QColor, kTypeColorCount> c;
    // The standard types, after Vaa3D's SWC colours (white undefined, black
    // soma, red axon, blue basal and magenta apical dendrites), made readable
    // on the light background.
    c[0] = QColor(150, 150, 150);  // undefined: grey
    c[1] = QColor(62, 62, 72);     // soma: charcoal
    c[2] = QColor(220, 45, 45);    // axon: red
    c[3] = QColor(40, 95, 230);    // basal dendrite: blue
    c[4] = QColor(195, 45, 200);   // apical dendrite: magenta
    c[5] = QColor(0, 165, 180);    // fork point: teal
    c[6] = QColor(215, 160, 0);    // end point: dark yellow
    // Custom types: hues a golden angle apart.
    for (int t = 7; t < kTypeColorCount; ++t)
      c[t] = QColor::fromHsvF(std::fmod(0.08 + (t - 7) * 0.618034, 1.0), 0.7, 0.8);
    return c;
  }();
  return kColors[TypeColorIndex(type)];
}

const std::array<QColor, kNodeKindCount>& KindColors() {
  static const std::array<QColor, kNodeKindCount> kColors = {
      QColor(150, 90, 200),   // isolated: violet
      QColor(40, 170, 60),    // leaf: green
      QColor(178, 178, 172),  // joint: neutral grey
      QColor(220, 40, 40),    // branching: red
      QColor(40, 90, 230),    // articulation: blue
  };
  return kColors;
}

Renderer::~Renderer() = default;

bool Renderer::Initialize(QString* error) {
  initializeOpenGLFunctions();
  QOpenGLContext* ctx = QOpenGLContext::currentContext();
  compat_context_ = ctx->format().profile() != QSurfaceFormat::CoreProfile;
  node_program_ = Build(WithColors(kNodeVertex), kNodeFragment, error);
  ring_program_ = Build(WithColors(kNodeVertex), kRingFragment, error);
  line_program_ = Build(WithColors(kNodeVertex), kLineFragment, error);
  ball_program_ = Build(WithColors(kBallVertex), kBallFragment, error);
  soma_program_ = Build(kSomaVertex, kSomaFragment, error);
  mesh_program_ = Build(kMeshVertex, kMeshFragment, error);
  outline_program_ = Build(kHullVertex, kHullFragment, error);
  if (!node_program_ || !ring_program_ || !line_program_ || !ball_program_ || !soma_program_ ||
      !mesh_program_ || !outline_program_)
    return false;

  glGenVertexArrays(1, &node_vao_);
  glGenVertexArrays(1, &ball_vao_);
  glGenVertexArrays(1, &mesh_vao_);
  GLuint buffers[10];
  glGenBuffers(10, buffers);
  node_vbo_ = buffers[0];
  moving_vbo_ = buffers[1];
  link_ibo_ = buffers[2];
  quad_vbo_ = buffers[3];
  highlight_ibo_ = buffers[4];
  mesh_vbo_ = buffers[5];
  mesh_nbo_ = buffers[6];
  mesh_ibo_ = buffers[7];
  mesh_edge_ibo_ = buffers[8];
  review_ibo_ = buffers[9];

  const float quad[] = {-1, -1, 1, -1, -1, 1, 1, 1};
  glBindBuffer(GL_ARRAY_BUFFER, quad_vbo_);
  glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  initialized_ = true;
  return true;
}

void Renderer::Release() {
  if (!initialized_) return;
  GLuint buffers[] = {node_vbo_, moving_vbo_, link_ibo_, quad_vbo_,      highlight_ibo_,
                      mesh_vbo_, mesh_nbo_,   mesh_ibo_, mesh_edge_ibo_, review_ibo_};
  glDeleteBuffers(10, buffers);
  GLuint vaos[] = {node_vao_, ball_vao_, mesh_vao_};
  glDeleteVertexArrays(3, vaos);
  node_program_.reset();
  ring_program_.reset();
  line_program_.reset();
  ball_program_.reset();
  soma_program_.reset();
  mesh_program_.reset();
  outline_program_.reset();
  initialized_ = false;
  node_capacity_ = link_capacity_ = node_slots_ = link_count_ = 0;
}

void Renderer::BindNodeAttributes(GLuint divisor) {
  glBindBuffer(GL_ARRAY_BUFFER, node_vbo_);
  const GLsizei stride = sizeof(NodeRecord);
  glEnableVertexAttribArray(kPos);
  glVertexAttribPointer(kPos, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
  glEnableVertexAttribArray(kRadius);
  glVertexAttribPointer(kRadius, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(12));
  glEnableVertexAttribArray(kKind);
  glVertexAttribPointer(kKind, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(16));
  glEnableVertexAttribArray(kType);
  glVertexAttribPointer(kType, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(20));
  glEnableVertexAttribArray(kLocked);
  glVertexAttribPointer(kLocked, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(24));
  glBindBuffer(GL_ARRAY_BUFFER, moving_vbo_);
  glEnableVertexAttribArray(kMoving);
  glVertexAttribPointer(kMoving, 1, GL_FLOAT, GL_FALSE, sizeof(float), nullptr);
  for (GLuint a : {kPos, kRadius, kKind, kType, kLocked, kMoving})
    glVertexAttribDivisor(a, divisor);
}

float Renderer::MarkerPixels(float ball_pixels, float link_pixels, bool joint, const Options& o) {
  float size = std::clamp(ball_pixels, o.node_min_pixels, o.node_max_pixels);
  if (joint) {
    size *= o.joint_scale;
    if (link_pixels > 0) {
      if (o.joint_spacing_fill * link_pixels < o.joint_min_pixels) return 0;
      size = std::min(size, o.joint_spacing_fill * link_pixels);
    }
    return std::max(size, o.joint_min_pixels);
  }
  if (link_pixels > 0)
    size = std::min(size, std::max(o.node_min_pixels, o.end_spacing_fill * link_pixels));
  return size;
}

void Renderer::SetMarkerUniforms(QOpenGLShaderProgram* p, const QMatrix4x4& projection,
                                 const Options& o, QSize px, float size_add,
                                 bool hide_crowded_joints) {
  // Pixels per model unit at depth 1 (in device pixels, the viewport's).
  p->setUniformValue("u_pixels_per_unit", float(projection(1, 1) * 0.5 * px.height()));
  p->setUniformValue("u_min_pixels", o.node_min_pixels);
  p->setUniformValue("u_max_pixels", o.node_max_pixels);
  p->setUniformValue("u_joint_min_pixels", o.joint_min_pixels);
  p->setUniformValue("u_joint_scale", o.joint_scale);
  p->setUniformValue("u_link", std::max(o.link_length, 0.0f));
  p->setUniformValue("u_end_fill", o.end_spacing_fill);
  p->setUniformValue("u_joint_fill", o.joint_spacing_fill);
  p->setUniformValue("u_size_add", size_add);
  p->setUniformValue("u_hide_crowded_joints", hide_crowded_joints ? 1 : 0);
}

void Renderer::DrawMeshOutline(const QMatrix4x4& vp, const Options& o, QSize px) {
  // Under everything else: no depth test, no depth writes.
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  auto over_background = [&](QVector3D rgb, float alpha) {
    QVector3D bg = Rgb(o.background);
    return QVector4D(bg * (1 - alpha) + rgb * alpha, 1.0f);
  };
  glBindVertexArray(mesh_vao_);
  outline_program_->bind();
  outline_program_->setUniformValue("u_view_projection", vp);
  outline_program_->setUniformValue(
      "u_clip_per_pixel", QVector2D(2.0f / std::max(1, px.width()), 2.0f / std::max(1, px.height())));
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh_ibo_);
  // The band from the back faces, then the mesh itself from the front
  // faces (each face is drawn once; where a hole shows back faces, it is
  // outlined too).
  glEnable(GL_CULL_FACE);
  if (mesh_inward_) glFrontFace(GL_CW);
  glCullFace(GL_FRONT);
  outline_program_->setUniformValue("u_expand", mesh_inward_ ? -kOutlinePixels : kOutlinePixels);
  outline_program_->setUniformValue("u_color", over_background(QVector3D(0.16f, 0.30f, 0.58f), 0.8f));
  glDrawElements(GL_TRIANGLES, GLsizei(mesh_face_count_ * 3), GL_UNSIGNED_INT, nullptr);
  glCullFace(GL_BACK);
  outline_program_->setUniformValue("u_expand", 0.0f);
  outline_program_->setUniformValue("u_color", over_background(QVector3D(0.45f, 0.58f, 0.80f), 0.16f));
  glDrawElements(GL_TRIANGLES, GLsizei(mesh_face_count_ * 3), GL_UNSIGNED_INT, nullptr);
  glFrontFace(GL_CCW);
  glDisable(GL_CULL_FACE);
  glBindVertexArray(0);
  glDepthMask(GL_TRUE);
  glEnable(GL_DEPTH_TEST);
}

void Renderer::Sync(DocumentMirror& mirror) {
  DocumentMirror::Dirty d = mirror.TakeDirty();
  const std::size_t n = mirror.records().size();
  const std::size_t m = mirror.link_count();
  bool nodes_all = d.all || n > node_capacity_ || d.nodes.size() * 4 > n;
  if (nodes_all || !d.nodes.empty()) UploadNodes(mirror, d.nodes, nodes_all);
  node_slots_ = n;
  bool links_all = d.all || m > link_capacity_ || d.links.size() * 4 > m;
  if (links_all || !d.links.empty()) UploadLinks(mirror, d.links, links_all);
  link_count_ = m;
  auto somas = mirror.type_counts().find(kSomaType);
  soma_count_ = somas == mirror.type_counts().end() ? 0 : somas->second;
}

void Renderer::UploadNodes(const DocumentMirror& mirror,
                           const std::vector<std::uint32_t>& slot_list, bool all) {
  const auto& rec = mirror.records();
  glBindBuffer(GL_ARRAY_BUFFER, node_vbo_);
  if (all) {
    if (rec.size() > node_capacity_ || node_capacity_ == 0) {
      node_capacity_ = std::max<std::size_t>(1024, rec.size() + rec.size() / 2);
      glBufferData(GL_ARRAY_BUFFER, node_capacity_ * sizeof(NodeRecord), nullptr, GL_DYNAMIC_DRAW);
      // The moving flags follow the node buffer's capacity.
      std::vector<float> flags(node_capacity_, 0.0f);
      for (std::uint32_t s : moving_slots_)
        if (s < flags.size()) flags[s] = 1.0f;
      glBindBuffer(GL_ARRAY_BUFFER, moving_vbo_);
      glBufferData(GL_ARRAY_BUFFER, flags.size() * sizeof(float), flags.data(), GL_DYNAMIC_DRAW);
      glBindBuffer(GL_ARRAY_BUFFER, node_vbo_);
    }
    if (!rec.empty()) {
      glBufferSubData(GL_ARRAY_BUFFER, 0, rec.size() * sizeof(NodeRecord), rec.data());
      uploaded_bytes_ += rec.size() * sizeof(NodeRecord);
    }
  } else {
    for (auto [first, last] : Ranges(slot_list, 16)) {
      if (first >= rec.size()) continue;
      last = std::min<std::uint32_t>(last, rec.size() - 1);
      std::size_t count = last - first + 1;
      glBufferSubData(GL_ARRAY_BUFFER, first * sizeof(NodeRecord), count * sizeof(NodeRecord),
                      &rec[first]);
      uploaded_bytes_ += count * sizeof(NodeRecord);
    }
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void Renderer::UploadLinks(const DocumentMirror& mirror, const std::vector<std::uint32_t>& links,
                           bool all) {
  const auto& ls = mirror.link_slots();
  // The element buffer is bound through the node VAO (it is VAO state).
  glBindVertexArray(node_vao_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, link_ibo_);
  if (all) {
    if (ls.size() > link_capacity_ || link_capacity_ == 0) {
      link_capacity_ = std::max<std::size_t>(1024, ls.size() + ls.size() / 2);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, link_capacity_ * 8, nullptr, GL_DYNAMIC_DRAW);
    }
    if (!ls.empty()) {
      glBufferSubData(GL_ELEMENT_ARRAY_BUFFER, 0, ls.size() * 8, ls.data());
      uploaded_bytes_ += ls.size() * 8;
    }
  } else {
    for (auto [first, last] : Ranges(links, 16)) {
      if (first >= ls.size()) continue;
      last = std::min<std::uint32_t>(last, ls.size() - 1);
      std::size_t count = last - first + 1;
      glBufferSubData(GL_ELEMENT_ARRAY_BUFFER, first * 8, count * 8, &ls[first]);
      uploaded_bytes_ += count * 8;
    }
  }
  glBindVertexArray(0);
}

void Renderer::SetMesh(const MeshGeometry* mesh) {
  mesh_face_count_ = mesh_edge_count_ = 0;
  glBindVertexArray(mesh_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, mesh_vbo_);
  if (!mesh) {
    glBufferData(GL_ARRAY_BUFFER, 0, nullptr, GL_STATIC_DRAW);
    glBindVertexArray(0);
    return;
  }
  glBufferData(GL_ARRAY_BUFFER, mesh->positions.size() * sizeof(float), mesh->positions.data(),
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(kPos);
  glVertexAttribPointer(kPos, 3, GL_FLOAT, GL_FALSE, 12, nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, mesh_nbo_);
  glBufferData(GL_ARRAY_BUFFER, mesh->normals.size() * sizeof(float), mesh->normals.data(),
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(kNormal);
  glVertexAttribPointer(kNormal, 3, GL_FLOAT, GL_FALSE, 12, nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh_ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, mesh->faces.size() * 4, mesh->faces.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh_edge_ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, mesh->edges.size() * 4, mesh->edges.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  mesh_face_count_ = mesh->faces.size() / 3;
  mesh_edge_count_ = mesh->edges.size() / 2;
  // Which way the faces turn: the signed volume they enclose (about the
  // bounds' centre, for precision). Negative: wound inwards, so that the
  // outline pushes the vertices the other way and draws the other faces.
  {
    const double c[3] = {(mesh->lo[0] + mesh->hi[0]) / 2, (mesh->lo[1] + mesh->hi[1]) / 2,
                         (mesh->lo[2] + mesh->hi[2]) / 2};
    auto at = [&](std::uint32_t v, int k) { return double(mesh->positions[3 * v + k]) - c[k]; };
    double volume = 0;
    for (std::size_t f = 0; f + 2 < mesh->faces.size(); f += 3) {
      const std::uint32_t a = mesh->faces[f], b = mesh->faces[f + 1], d = mesh->faces[f + 2];
      volume += at(a, 0) * (at(b, 1) * at(d, 2) - at(b, 2) * at(d, 1)) -
                at(a, 1) * (at(b, 0) * at(d, 2) - at(b, 2) * at(d, 0)) +
                at(a, 2) * (at(b, 0) * at(d, 1) - at(b, 1) * at(d, 0));
    }
    mesh_inward_ = volume < 0;
  }
  uploaded_bytes_ += mesh->positions.size() * 8 + mesh->faces.size() * 4 + mesh->edges.size() * 4;
}

namespace {

// The groups' node and link slots in one index list, and for each group its
// (node offset, node count, link offset, link count) in it.
std::vector<std::uint32_t> PackGroups(const std::vector<Renderer::HighlightGroup>& groups,
                                      std::vector<std::array<std::size_t, 4>>* ranges) {
  std::vector<std::uint32_t> all;
  ranges->clear();
  for (const Renderer::HighlightGroup& g : groups) {
    std::array<std::size_t, 4> r{};
    r[0] = all.size();
    r[1] = g.node_slots.size();
    all.insert(all.end(), g.node_slots.begin(), g.node_slots.end());
    r[2] = all.size();
    r[3] = g.link_slots.size();
    all.insert(all.end(), g.link_slots.begin(), g.link_slots.end());
    ranges->push_back(r);
  }
  return all;
}

}  // namespace

void Renderer::UploadIndices(GLuint ibo, const std::vector<std::uint32_t>& all) {
  glBindVertexArray(node_vao_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, all.size() * 4, all.empty() ? nullptr : all.data(),
               GL_DYNAMIC_DRAW);
  glBindVertexArray(0);
}

void Renderer::SetHighlights(std::vector<HighlightGroup> groups) {
  highlights_ = std::move(groups);
  UploadIndices(highlight_ibo_, PackGroups(highlights_, &highlight_ranges_));
}

void Renderer::SetReview(ReviewLayer layer) {
  review_ = std::move(layer);
  std::vector<std::uint32_t> all = PackGroups(review_.reviewers, &review_ranges_);
  review_stale_offset_ = all.size();
  all.insert(all.end(), review_.stale_slots.begin(), review_.stale_slots.end());
  review_stale_links_offset_ = all.size();
  all.insert(all.end(), review_.stale_link_slots.begin(), review_.stale_link_slots.end());
  UploadIndices(review_ibo_, all);
}

void Renderer::SetMoving(const std::vector<std::uint32_t>& slot_list) {
  moving_slots_ = slot_list;
  std::vector<float> flags(node_capacity_, 0.0f);
  for (std::uint32_t s : slot_list)
    if (s < flags.size()) flags[s] = 1.0f;
  glBindBuffer(GL_ARRAY_BUFFER, moving_vbo_);
  glBufferData(GL_ARRAY_BUFFER, flags.size() * sizeof(float), flags.data(), GL_DYNAMIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void Renderer::ClearMoving() {
  if (moving_slots_.empty()) return;
  SetMoving({});
}

void Renderer::Draw(const QMatrix4x4& view, const QMatrix4x4& projection, const QMatrix4x4& preview,
                    const Options& o, QSize px) {
  glViewport(0, 0, px.width(), px.height());
  glClearColor(o.background.redF(), o.background.greenF(), o.background.blueF(), 1.0f);
  glClearDepthf(1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glEnable(GL_PROGRAM_POINT_SIZE);
  if (compat_context_) glEnable(GL_POINT_SPRITE);
  const QMatrix4x4 vp = projection * view;

  if (o.show_mesh && o.mesh_outline && !o.mesh_wireframe && mesh_face_count_ > 0)
    DrawMeshOutline(vp, o, px);

  if (node_slots_ > 0 && soma_count_ > 0) {
    // Somas, opaque, before what they may hide.
    glBindVertexArray(ball_vao_);
    BindNodeAttributes(1);
    glBindBuffer(GL_ARRAY_BUFFER, quad_vbo_);
    glEnableVertexAttribArray(kCorner);
    glVertexAttribPointer(kCorner, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    glVertexAttribDivisor(kCorner, 0);
    soma_program_->bind();
    soma_program_->setUniformValue("u_view", view);
    soma_program_->setUniformValue("u_projection", projection);
    soma_program_->setUniformValue("u_preview", preview);
    // In device pixels (the viewport's), like the points' sizes.
    // A radius, at least the widest marker's: the soma's own marker, inside
    // the ball, never shows past it.
    soma_program_->setUniformValue("u_min_pixels", o.node_max_pixels * 1.1f);
    soma_program_->setUniformValue("u_viewport_height", float(px.height()));
    soma_program_->setUniformValue("u_color", Rgb(TypeColor(kSomaType)));
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(node_slots_));
    glBindVertexArray(0);
  }

  if (node_slots_ > 0) {
    glBindVertexArray(node_vao_);
    BindNodeAttributes(0);

    // Links: dark grey, or by type in the type's colour, a little darker.
    line_program_->bind();
    line_program_->setUniformValue("u_view_projection", vp);
    line_program_->setUniformValue("u_preview", preview);
    // Every link end is where its node is (a hidden joint's too).
    SetMarkerUniforms(line_program_.get(), projection, o, px, 0, false);
    line_program_->setUniformValue("u_joint_scale", 1.0f);  // every link end is drawn
    line_program_->setUniformValue("u_uniform_color", o.color_by_type ? 0 : 1);
    line_program_->setUniformValue("u_color", QVector4D(0.30f, 0.32f, 0.36f, 1.0f));
    line_program_->setUniformValue("u_shade", 0.85f);
    SetNodeColors(line_program_.get(), o.color_by_type);
    // Dense documents get thin links (cheaper, and less cluttered).
    glLineWidth(node_slots_ > 20000 ? 1.0f : 1.6f);
    if (link_count_ > 0) {
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, link_ibo_);
      glDrawElements(GL_LINES, GLsizei(link_count_ * 2), GL_UNSIGNED_INT, nullptr);
    }
    // Reviewed links, in each reviewer's colour; stale ones in the stale
    // colour.
    if (!review_ranges_.empty() || !review_.stale_link_slots.empty()) {
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, review_ibo_);
      glLineWidth(node_slots_ > 20000 ? 2.5f : 4.0f);
      line_program_->setUniformValue("u_uniform_color", 1);
      for (std::size_t g = 0; g < review_ranges_.size(); ++g) {
        const auto& r = review_ranges_[g];
        if (r[3] == 0) continue;
        const QColor& c = review_.reviewers[g].color;
        line_program_->setUniformValue("u_color", QVector4D(c.redF(), c.greenF(), c.blueF(), 1));
        glDrawElements(GL_LINES, GLsizei(r[3]), GL_UNSIGNED_INT, reinterpret_cast<void*>(r[2] * 4));
      }
      if (!review_.stale_link_slots.empty()) {
        const QColor& c = review_.stale_color;
        line_program_->setUniformValue("u_color", QVector4D(c.redF(), c.greenF(), c.blueF(), 1));
        glDrawElements(GL_LINES, GLsizei(review_.stale_link_slots.size()), GL_UNSIGNED_INT,
                       reinterpret_cast<void*>(review_stale_links_offset_ * 4));
      }
    }
    // Selected branches.
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, highlight_ibo_);
    glLineWidth(5.0f);
    for (std::size_t g = 0; g < highlights_.size(); ++g) {
      const auto& r = highlight_ranges_[g];
      if (r[3] == 0) continue;
      const QColor& c = highlights_[g].color;
      line_program_->setUniformValue("u_uniform_color", 1);
      line_program_->setUniformValue("u_color", QVector4D(c.redF(), c.greenF(), c.blueF(), 1));
      glDrawElements(GL_LINES, GLsizei(r[3]), GL_UNSIGNED_INT, reinterpret_cast<void*>(r[2] * 4));
    }
    glLineWidth(1.0f);

    // Reviewed nodes: a disc in the reviewer's colour behind the node
    // (crowded joints too: a reviewed branch reads as a coloured line).
    if (!review_ranges_.empty()) {
      ring_program_->bind();
      ring_program_->setUniformValue("u_view_projection", vp);
      ring_program_->setUniformValue("u_preview", preview);
      ring_program_->setUniformValue("u_shade", 1.0f);
      ring_program_->setUniformValue("u_uniform_color", 1);
      ring_program_->setUniformValue("u_style", 1);
      SetMarkerUniforms(ring_program_.get(), projection, o, px, 8.0f, false);
      SetNodeColors(ring_program_.get(), o.color_by_type);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, review_ibo_);
      for (std::size_t g = 0; g < review_ranges_.size(); ++g) {
        const auto& r = review_ranges_[g];
        if (r[1] == 0) continue;
        const QColor& c = review_.reviewers[g].color;
        ring_program_->setUniformValue("u_color", QVector4D(c.redF(), c.greenF(), c.blueF(), 1));
        glDrawElements(GL_POINTS, GLsizei(r[1]), GL_UNSIGNED_INT,
                       reinterpret_cast<void*>(r[0] * 4));
      }
    }

    // Nodes.
    node_program_->bind();
    node_program_->setUniformValue("u_view_projection", vp);
    node_program_->setUniformValue("u_preview", preview);
    SetMarkerUniforms(node_program_.get(), projection, o, px, 0, true);
    node_program_->setUniformValue("u_uniform_color", 0);
    node_program_->setUniformValue("u_shade", 1.0f);
    SetNodeColors(node_program_.get(), o.color_by_type);
    glDrawArrays(GL_POINTS, 0, GLsizei(node_slots_));
    ring_program_->bind();
    ring_program_->setUniformValue("u_view_projection", vp);
    ring_program_->setUniformValue("u_preview", preview);
    ring_program_->setUniformValue("u_shade", 1.0f);
    ring_program_->setUniformValue("u_uniform_color", 1);
    // Stale marks: a dashed ring, outside the selection's.
    if (!review_.stale_slots.empty()) {
      ring_program_->setUniformValue("u_style", 2);
      SetMarkerUniforms(ring_program_.get(), projection, o, px, 14.0f, false);
      const QColor& c = review_.stale_color;
      ring_program_->setUniformValue("u_color", QVector4D(c.redF(), c.greenF(), c.blueF(), 1));
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, review_ibo_);
      glDrawElements(GL_POINTS, GLsizei(review_.stale_slots.size()), GL_UNSIGNED_INT,
                     reinterpret_cast<void*>(review_stale_offset_ * 4));
    }
    // Selected nodes: rings around them, one group per user.
    ring_program_->setUniformValue("u_style", 0);
    // Rings mark every selected node, crowded or not.
    SetMarkerUniforms(ring_program_.get(), projection, o, px, 9.0f, false);
    SetNodeColors(ring_program_.get(), o.color_by_type);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, highlight_ibo_);
    for (std::size_t g = 0; g < highlights_.size(); ++g) {
      const auto& r = highlight_ranges_[g];
      if (r[1] == 0) continue;
      const QColor& c = highlights_[g].color;
      ring_program_->setUniformValue("u_color", QVector4D(c.redF(), c.greenF(), c.blueF(), 1));
      glDrawElements(GL_POINTS, GLsizei(r[1]), GL_UNSIGNED_INT, reinterpret_cast<void*>(r[0] * 4));
    }
    glBindVertexArray(0);
  }

  // Translucent layers: no depth writes, blended over what is drawn.
  glEnable(GL_BLEND);
  // The frame stays opaque (alpha 1) where translucent layers are blended.
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);

  if (o.show_balls && node_slots_ > 0) {
    glBindVertexArray(ball_vao_);
    BindNodeAttributes(1);
    glBindBuffer(GL_ARRAY_BUFFER, quad_vbo_);
    glEnableVertexAttribArray(kCorner);
    glVertexAttribPointer(kCorner, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    glVertexAttribDivisor(kCorner, 0);
    ball_program_->bind();
    ball_program_->setUniformValue("u_view", view);
    ball_program_->setUniformValue("u_projection", projection);
    ball_program_->setUniformValue("u_preview", preview);
    ball_program_->setUniformValue("u_alpha", 0.16f);
    SetNodeColors(ball_program_.get(), o.color_by_type);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(node_slots_));
    glBindVertexArray(0);
  }

  if (o.show_mesh && mesh_face_count_ > 0) {
    glBindVertexArray(mesh_vao_);
    mesh_program_->bind();
    mesh_program_->setUniformValue("u_view_projection", vp);
    mesh_program_->setUniformValue("u_view", view);
    if (o.mesh_wireframe) {
      mesh_program_->setUniformValue("u_lit", 0);
      mesh_program_->setUniformValue("u_color", QVector4D(0.25f, 0.35f, 0.55f, 0.18f));
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh_edge_ibo_);
      glDrawElements(GL_LINES, GLsizei(mesh_edge_count_ * 2), GL_UNSIGNED_INT, nullptr);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh_ibo_);
    } else {
      mesh_program_->setUniformValue("u_lit", 1);
      mesh_program_->setUniformValue("u_color", QVector4D(0.45f, 0.58f, 0.80f, 0.24f));
      glEnable(GL_CULL_FACE);
      // Back faces first, then front faces: a cheap, order-stable translucency.
      // A dense mesh shows its front shell only: the inner surface adds little
      // under so many faces and would double the cost of every frame.
      const bool dense = mesh_face_count_ > kDenseMeshFaces;
      for (GLenum cull : {GL_FRONT, GL_BACK}) {
        if (dense && cull == GL_FRONT) continue;
        glCullFace(cull);
        glDrawElements(GL_TRIANGLES, GLsizei(mesh_face_count_ * 3), GL_UNSIGNED_INT, nullptr);
      }
      glDisable(GL_CULL_FACE);
    }
    glBindVertexArray(0);
  }

  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  if (QOpenGLContext::currentContext()) {
    // Leave the program state clean for QPainter.
    node_program_->release();
  }
}

}  // namespace skeletonlab::desktop
