// Renderer: the OpenGL side of the viewport (OpenGL 3.3, through Qt's
// function resolver; Mesa's llvmpipe under Xvfb is enough).
//
// Buffers follow the model by deltas: Sync() takes the mirror's dirty node
// slots and link positions and uploads only those (coalesced into ranges; the
// whole buffer only after a snapshot, a growth past capacity, or when more
// than a quarter changed). Nothing is rebuilt per frame.
//
// What it draws, in order:
//   mesh outline with the shaded mesh (optional, on by default), before
//                anything else: the mesh's back faces with their vertices
//                pushed out along their normals by 1.5 pixels on screen, in
//                the outline colour, then its front faces as they are in a
//                faint fill over them, both without depth (each face drawn
//                once); a band of 1.5 pixels stays all round the mesh's
//                outline however thin it is on screen (a neuron's tubes of
//                a pixel), under the skeleton, which it never hides
//   links        lines between node slots (an index buffer into the nodes)
//   review       (review mode, or review marks shown) each reviewer's fresh
//                marks in the reviewer's colour: the links between two of
//                their marked nodes as wide lines, and a disc behind each
//                marked node; stale marks as a dashed ring (stale_color),
//                and the links between two of them in that colour
//   highlights   selected branches as wide lines and selected nodes as rings,
//                one group per user in the user's colour
//   somas        nodes of type 1 as opaque outlined spheres of their radius,
//                never smaller on screen than a node (instanced camera-facing
//                quads), first, so that they hide what lies behind them
//   nodes        point sprites shaded as small spheres, coloured by kind:
//                branching red, leaf green, articulation blue, joint neutral
//                grey, isolated violet; or by SWC type (TypeColor, links too);
//                a locked node is a square in a dark frame. A marker is as
//                wide as the node's ball on screen, within
//                [node_min_pixels, node_max_pixels] (joints joint_scale of
//                that, at least joint_min_pixels), and, so that neighbours
//                do not merge, no wider than the document's typical link
//                seen at the node's depth times end_spacing_fill (ends,
//                branchings: 1.5 links) or joint_spacing_fill (joints).
//                A neuron whose radii are a pixel on screen shows dots of
//                the smallest size at its ends and branchings; a skeleton
//                with huge radii markers of the largest size, never a blob.
//                Joints whose links are shorter on screen than their
//                smallest marker are left to their links (unless locked;
//                a selected one keeps its ring)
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
    bool mesh_outline = true;    // the shaded mesh's outline and fill underneath
    // Node markers (diameters in device pixels; see above). Joints are drawn
    // joint_scale as wide, and never under joint_min_pixels.
    float node_min_pixels = 6;
    float node_max_pixels = 11;
    float joint_min_pixels = 2.5f;
    float joint_scale = 0.6f;
    // The document's typical link length (model units; 0: no cap) and how
    // much of it on screen a marker may take.
    float link_length = 0;
    float end_spacing_fill = 1.5f;
    float joint_spacing_fill = 0.8f;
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
  // Review marks: one group per reviewer (nodes with a fresh mark of theirs,
  // links between two of them), drawn in order (the last on top), and the
  // slots of nodes with a stale mark. Empty: none drawn.
  struct ReviewLayer {
    std::vector<HighlightGroup> reviewers;
    std::vector<std::uint32_t> stale_slots;
    std::vector<std::uint32_t> stale_link_slots;  // pairs: links between two stale marks
    QColor stale_color{214, 96, 0};
  };
  void SetReview(ReviewLayer layer);
  // Marks node slots as moving (drawn through the preview transform).
  void SetMoving(const std::vector<std::uint32_t>& slot_list);
  void ClearMoving();

  void Draw(const QMatrix4x4& view, const QMatrix4x4& projection, const QMatrix4x4& preview,
            const Options& options, QSize viewport_pixels);

  // The diameter in pixels of a node marker as the node shader computes it:
  // `ball_pixels` the node's ball diameter on screen, `link_pixels` the
  // typical link on screen (0: no cap); 0 for a joint left to its links.
  static float MarkerPixels(float ball_pixels, float link_pixels, bool joint, const Options& o);

  std::size_t uploaded_bytes() const { return uploaded_bytes_; }
  std::size_t mesh_faces() const { return mesh_face_count_; }

 private:
  void UploadNodes(const DocumentMirror& mirror, const std::vector<std::uint32_t>& slot_list,
                   bool all);
  void UploadLinks(const DocumentMirror& mirror, const std::vector<std::uint32_t>& links, bool all);
  void BindNodeAttributes(GLuint divisor);
  // The node shaders' marker-size uniforms.
  void SetMarkerUniforms(QOpenGLShaderProgram* p, const QMatrix4x4& projection, const Options& o,
                         QSize viewport_pixels, float size_add, bool hide_crowded_joints);
  // The mesh's outline and faint fill, under what follows.
  void DrawMeshOutline(const QMatrix4x4& view_projection, const Options& o,
                       QSize viewport_pixels);

  bool initialized_ = false;
  std::unique_ptr<QOpenGLShaderProgram> node_program_, ring_program_, line_program_, ball_program_,
      soma_program_, mesh_program_, outline_program_;
  GLuint node_vao_ = 0, ball_vao_ = 0, mesh_vao_ = 0;
  // The width of the mesh's outline band, in device pixels.
  static constexpr float kOutlinePixels = 1.5f;
  bool mesh_inward_ = false;  // the mesh's faces are wound inwards
  GLuint node_vbo_ = 0, moving_vbo_ = 0, link_ibo_ = 0, quad_vbo_ = 0;
  GLuint highlight_ibo_ = 0;
  GLuint mesh_vbo_ = 0, mesh_nbo_ = 0, mesh_ibo_ = 0, mesh_edge_ibo_ = 0;
  std::size_t node_capacity_ = 0, link_capacity_ = 0;
  std::size_t node_slots_ = 0, link_count_ = 0;
  std::uint64_t soma_count_ = 0;  // type-1 nodes (none: no soma pass)
  std::vector<std::uint32_t> moving_slots_;
  std::vector<HighlightGroup> highlights_;
  bool highlights_dirty_ = false;
  // Uploads an index list into `ibo` (bound with the node vertex array).
  void UploadIndices(GLuint ibo, const std::vector<std::uint32_t>& all);
  std::vector<std::array<std::size_t, 4>> highlight_ranges_;  // node off, count, link off, count
  GLuint review_ibo_ = 0;
  ReviewLayer review_;
  std::vector<std::array<std::size_t, 4>> review_ranges_;  // as highlight_ranges_
  std::size_t review_stale_offset_ = 0;                    // into review_ibo_
  std::size_t review_stale_links_offset_ = 0;
  std::size_t mesh_face_count_ = 0, mesh_edge_count_ = 0;
  // Above this many faces the shaded mesh is drawn in one pass (front faces).
  static constexpr std::size_t kDenseMeshFaces = 250000;
  std::size_t uploaded_bytes_ = 0;
  bool compat_context_ = true;
};

}  // namespace skeletonlab::desktop
