// Renderer: the OpenGL side of the viewport (OpenGL 3.3, through Qt's
// function resolver; Mesa's llvmpipe under Xvfb is enough).
//
// Buffers follow the model by deltas: Sync() takes the mirror's dirty node
// slots and link positions and uploads only those (coalesced into ranges; the
// whole buffer only after a snapshot, a growth past capacity, or when more
// than a quarter changed). Nothing is rebuilt per frame.
//
// What it draws, in order:
//   links        lines between node slots (an index buffer into the nodes)
//   highlights   selected branches as wide lines and selected nodes as rings,
//                one group per user in the user's colour
//   somas        nodes of type 1 as opaque outlined spheres of their radius,
//                never smaller on screen than a node (instanced camera-facing
//                quads), first, so that they hide what lies behind them
//   nodes        point sprites shaded as small spheres, coloured by kind:
//                branching red, leaf green, articulation blue, joint neutral
//                grey, isolated violet; or by SWC type (TypeColor, links too);
//                a locked node is a square in a dark frame
//   balls        optional translucent spheres of each node's radius
//                (instanced camera-facing quads)
//   mesh         optional, translucent shaded (back faces, then front faces)
//                or wireframe (unique edges)
// Nodes being dragged carry a flag and are drawn through a preview transform
// (a uniform), so a drag costs no buffer upload per frame.
//
// REQUIRES: every method but the constructor runs with the widget's GL
// context current (inside initializeGL / paintGL, or after makeCurrent()).
#pragma once

#include <QColor>
#include <QMatrix4x4>
#include <QOpenGLExtraFunctions>
#include <QOpenGLShaderProgram>
#include <array>
#include <memory>
#include <vector>

#include "client/desktop/model/document_mirror.h"

namespace skeletonlab::desktop {

struct MeshGeometry;

// Colours of the node kinds, indexed by NodeKind.
const std::array<QColor, kNodeKindCount>& KindColors();
// Colours of the SWC types (Node.type): the standard ones after Vaa3D's
// (undefined grey, soma charcoal, axon red, basal dendrite blue, apical
// dendrite magenta, fork point teal, end point dark yellow), then one hue per
// custom type. The table has kTypeColorCount entries; a type past it shares
// the colour of TypeColorIndex(type).
inline constexpr int kTypeColorCount = 32;
int TypeColorIndex(std::uint32_t type);
const QColor& TypeColor(std::uint32_t type);

class Renderer : protected QOpenGLExtraFunctions {
 public:
  struct Options {
    bool show_balls = false;
    bool show_mesh = true;
    bool mesh_wireframe = false;
    bool color_by_type = false;  // nodes (and links) by SWC type instead of by kind
    float node_size = 9;      // pixels
    float joint_scale = 0.6;  // joints are drawn this much smaller
    QColor background{236, 239, 243};
  };

  // One user's highlighted selection.
  struct HighlightGroup {
    QColor color;
    std::vector<std::uint32_t> node_slots;
    std::vector<std::uint32_t> link_slots;  // pairs of node slots
  };

  Renderer() = default;
  ~Renderer();
  // False (with *error) when the context lacks what the shaders need.
  bool Initialize(QString* error);
  // Releases every GL object (the context is about to go).
  void Release();

  // Uploads what changed in the mirror since the last call.
  void Sync(DocumentMirror& mirror);
  void SetMesh(const MeshGeometry* mesh);
  void SetHighlights(std::vector<HighlightGroup> groups);
  // Marks node slots as moving (drawn through the preview transform).
  void SetMoving(const std::vector<std::uint32_t>& slot_list);
  void ClearMoving();

  void Draw(const QMatrix4x4& view, const QMatrix4x4& projection, const QMatrix4x4& preview,
            const Options& options, QSize viewport_pixels);

  std::size_t uploaded_bytes() const { return uploaded_bytes_; }
  std::size_t mesh_faces() const { return mesh_face_count_; }

 private:
  void UploadNodes(const DocumentMirror& mirror, const std::vector<std::uint32_t>& slot_list,
                   bool all);
  void UploadLinks(const DocumentMirror& mirror, const std::vector<std::uint32_t>& links, bool all);
  void BindNodeAttributes(GLuint divisor);

  bool initialized_ = false;
  std::unique_ptr<QOpenGLShaderProgram> node_program_, ring_program_, line_program_, ball_program_,
      soma_program_, mesh_program_;
  GLuint node_vao_ = 0, ball_vao_ = 0, mesh_vao_ = 0;
  GLuint node_vbo_ = 0, moving_vbo_ = 0, link_ibo_ = 0, quad_vbo_ = 0;
  GLuint highlight_ibo_ = 0;
  GLuint mesh_vbo_ = 0, mesh_nbo_ = 0, mesh_ibo_ = 0, mesh_edge_ibo_ = 0;
  std::size_t node_capacity_ = 0, link_capacity_ = 0;
  std::size_t node_slots_ = 0, link_count_ = 0;
  std::uint64_t soma_count_ = 0;  // type-1 nodes (none: no soma pass)
  std::vector<std::uint32_t> moving_slots_;
  std::vector<HighlightGroup> highlights_;
  bool highlights_dirty_ = false;
  std::vector<std::array<std::size_t, 4>> highlight_ranges_;  // node off, count, link off, count
  std::size_t mesh_face_count_ = 0, mesh_edge_count_ = 0;
  // Above this many faces the shaded mesh is drawn in one pass (front faces).
  static constexpr std::size_t kDenseMeshFaces = 250000;
  std::size_t uploaded_bytes_ = 0;
  bool compat_context_ = true;
};

}  // namespace skeletonlab::desktop
