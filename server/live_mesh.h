// A mesh ready for operations: its description, its triangles and their
// spatial index. The registry builds one per mesh and shares it between the
// documents it is attached to and the mesh commands (mesh_commands.h).
#pragma once

#include <memory>
#include <string>

#include "skeletonlab/mesh/surface_query.h"
#include "skeletonlab/mesh/triangle_mesh.h"
#include "skeletonlab/v1/meshes.pb.h"

namespace skeletonlab::server {

namespace v1 = ::skeletonlab::v1;

struct LiveMesh {
  std::string id;
  v1::Mesh info;
  std::shared_ptr<const SurfaceQuery> surface;  // built once per mesh
  std::shared_ptr<const TriangleMesh> mesh;     // the triangles (for download, extraction)
};

}  // namespace skeletonlab::server
