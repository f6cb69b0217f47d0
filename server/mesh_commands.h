// The server's use of the mesh library and the mesh-based operations:
// parsing uploads, building spatial indexes, binding the mesh commands, the
// quality check and extraction.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "commands.h"
#include "live_mesh.h"
#include "skeletonlab/mesh/surface_query.h"
#include "skeletonlab/mesh/triangle_mesh.h"
#include "skeletonlab/v1/editing.pb.h"
#include "skeletonlab/v1/meshes.pb.h"

namespace skeletonlab::server {

// The spatial index of a mesh (an AABB tree), built once.
StatusOr<std::shared_ptr<const SurfaceQuery>> BuildSurface(const TriangleMesh& mesh);

// Parses an uploaded mesh file: the triangles and the description (id = content
// hash of the bytes). INVALID_ARGUMENT for a malformed file; RESOURCE_EXHAUSTED
// over `max_faces`.
StatusOr<std::pair<TriangleMesh, v1::Mesh>> ParseUpload(const std::string& data,
                                                       const std::string& file_name,
                                                       std::size_t max_faces);

// fix-external, recenter, estimate-radii, align-to-mesh.
StatusOr<BoundCommand> BindMeshCommand(const v1::Command& c, const std::string& op,
                                       const SurfaceQuery* surface);

// The quality report, with the mesh when given.
StatusOr<v1::CheckReport> RunCheck(const Skeleton& s, const SurfaceQuery* surface);

// Mean-curvature-flow extraction with radii from the surface.
StatusOr<Skeleton> RunExtract(const LiveMesh& mesh, const v1::ExtractParams& params,
                              const std::function<void(const v1::Progress&)>& progress,
                              const std::function<bool()>& cancelled);

}  // namespace skeletonlab::server
