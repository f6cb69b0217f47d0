// extract (docs/architecture.md, "Check and extract"): a new skeleton from a
// closed mesh, by CGAL's mean-curvature-flow skeletonization (Tagliasacchi et
// al. 2012), with radii estimated from the surface.
//
// Each connected component of the mesh is contracted on its own (CGAL requires
// one component), one contraction step at a time: contract_geometry,
// collapse_edges, split_faces, detect_degeneracies, exactly as CGAL's
// contract_until_convergence, with the progress callback called and the cancel
// flag checked between steps. The contracted meso-skeleton is then turned into
// a curve (convert_to_skeleton), and every node's radius is its distance to the
// closest point of the original surface. Node ids are given from 0, component
// by component. CGAL orders some edge collapses by memory address, so two runs
// on one mesh may give slightly different node sets; the topology (components,
// loops, leaf-ending branches) is what stays.
//
// Parameters (ExtractParams), with CGAL's defaults:
//   max_triangle_angle   110 degrees; remeshing splits faces with a larger angle.
//                        Must lie in (60, 180).
//   min_edge_length      0.002, a fraction of the component's bounding-box
//                        diagonal (CGAL's default); shorter edges are collapsed.
//                        Must be > 0.
//   max_iterations       500 contraction steps per component, >= 1.
//   area_variation_factor  1e-4: converged when one step changes the area by less
//                        than this fraction of the original area. >= 0.
//   quality_speed_tradeoff  0.1 (w_H): lower converges faster, worse skeleton. > 0.
//   medially_centered_speed_tradeoff  0.2 (w_M): higher is closer to the medial
//                        axis and slower; used when is_medially_centered. > 0.
//   is_medially_centered true: attract the contraction to the Voronoi poles.
//
// Returns INVALID_ARGUMENT for bad parameters or a malformed mesh (reason
// BAD_MESH), or one without faces (EMPTY_MESH); FAILED_PRECONDITION when the
// mesh is non-manifold (MESH_NOT_MANIFOLD), open (MESH_NOT_CLOSED) or not
// orientable (MESH_NOT_ORIENTABLE), the message saying how many edges or
// vertices are at fault; CANCELLED when the flag was raised (nothing is
// produced); INTERNAL when CGAL fails (its message is kept).
// REQUIRES: `cancel`, when given, outlives the call. The callback runs on the
// calling thread.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/mesh/triangle_mesh.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

struct ExtractParams {
  double max_triangle_angle = 110.0;              // degrees
  double min_edge_length = 0.002;                 // fraction of the bounding-box diagonal
  int max_iterations = 500;                       // per component
  double area_variation_factor = 1e-4;            // fraction of the original area
  double quality_speed_tradeoff = 0.1;            // w_H
  double medially_centered_speed_tradeoff = 0.2;  // w_M
  bool is_medially_centered = true;
};

struct ExtractProgress {
  std::size_t component = 0;   // 0-based index of the component being contracted
  std::size_t components = 1;  // mesh components in all
  int iteration = 0;           // contraction steps done in this component
  int max_iterations = 0;
  double area_ratio = 1;      // meso-skeleton area / original area of the component
  double area_variation = 1;  // |area change of the last step| / original area
  // Estimated fraction of the component's contraction done, in [0, 1), never
  // decreasing: the larger of iteration / max_iterations and how far the area
  // variation has fallen towards the convergence threshold on a log scale
  // (log variation / log area_variation_factor), the criterion that ends the
  // contraction; each component's first event starts from that component's 0.
  double fraction = 0;
  // The whole extraction's estimated fraction: (component + fraction) /
  // components.
  double overall = 0;
};

using ExtractProgressCallback = std::function<void(const ExtractProgress&)>;

struct ExtractResult {
  Skeleton skeleton;
  std::size_t components = 0;   // mesh components contracted
  std::vector<int> iterations;  // contraction steps per component
  std::vector<bool> converged;  // per component: area criterion met before max_iterations
};

StatusOr<ExtractResult> ExtractSkeleton(const TriangleMesh& mesh, const ExtractParams& params,
                                        const ExtractProgressCallback& progress = nullptr,
                                        const std::atomic<bool>* cancel = nullptr);

}  // namespace skeletonlab
