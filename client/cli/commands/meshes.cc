// Commands on meshes: upload, attach, detach, info, and skeleton extraction.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "commands/common.h"
#include "operations.h"

namespace skeletonlab::cli {
namespace {

using client::Error;
using client::Result;

Result<v1::Mesh> Upload(Context& ctx, const std::string& path) {
  RequireReadable(path);
  std::ifstream probe(path, std::ios::binary | std::ios::ate);
  std::uint64_t size = static_cast<std::uint64_t>(std::max<std::streamoff>(0, probe.tellg()));
  ProgressPrinter progress(ctx);
  return ctx.client->UploadMeshFile(path, TransferProgress(&progress, "uploading", size), ctx.Call());
}

void PrintMeshHuman(Context& ctx, const v1::Mesh& m) {
  *ctx.out << "mesh " << m.id() << " \"" << m.name() << "\": " << m.vertices() << " vertices, "
           << m.faces() << " triangles, " << m.components()
           << (m.components() == 1 ? " component, " : " components, ")
           << (m.closed() ? "closed" : "open") << ", " << (m.manifold() ? "manifold" : "non-manifold")
           << "\n";
}

// A mesh as --json or as text.
void PrintMesh(Context& ctx, const v1::Mesh& m) {
  if (ctx.json)
    PrintJson(ctx, MeshJson(m));
  else
    PrintMeshHuman(ctx, m);
}

// Also accepts the mesh as a file, which is uploaded first.
bool LooksLikeMeshId(const std::string& s) {
  return s.size() >= 8 && std::all_of(s.begin(), s.end(), [](char c) {
           return std::isxdigit(static_cast<unsigned char>(c));
         });
}

// A mesh named on the command line: a file, uploaded first, or a stored
// mesh's id. A usage error saying `not_a_mesh` when it is neither.
client::Result<std::string> MeshArgument(Context& ctx, const std::string& arg,
                                         const std::string& not_a_mesh) {
  if (IsFile(arg)) {
    auto up = Upload(ctx, arg);
    if (!up.ok()) return up.error();
    return up->id();
  }
  if (!LooksLikeMeshId(arg)) throw UsageError(not_a_mesh);
  return arg;
}

int RunMeshUpload(Context& ctx, const ParsedArgs& a) {
  auto r = Upload(ctx, a.positionals[0]);
  if (!r.ok()) return Refused(ctx, r.error());
  PrintMesh(ctx, *r);
  return kExitOk;
}

int RunMeshAttach(Context& ctx, const ParsedArgs& a) {
  const std::string& arg = a.positionals[1];
  auto mesh = MeshArgument(ctx, arg,
                           "mesh attach: " + arg + " is neither a readable file nor a mesh id");
  if (!mesh.ok()) return Refused(ctx, mesh.error());
  v1::AttachMeshRequest req;
  req.set_document(a.positionals[0]);
  req.set_mesh(*mesh);
  auto r = ctx.client->AttachMesh(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    Json j = MeshJson(*r);
    j["document"] = req.document();
    PrintJson(ctx, j);
  } else {
    PrintMeshHuman(ctx, *r);
    *ctx.out << "attached to " << req.document() << "\n";
  }
  return kExitOk;
}

int RunMeshDetach(Context& ctx, const ParsedArgs& a) {
  v1::AttachMeshRequest req;
  req.set_document(a.positionals[0]);
  auto r = ctx.client->AttachMesh(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json)
    PrintJson(ctx, Json{{"document", req.document()}, {"mesh", nullptr}});
  else
    *ctx.out << "detached the mesh of " << req.document() << "\n";
  return kExitOk;
}

// The bounding box line of `mesh info`.
void PrintBounds(Context& ctx, const v1::Mesh& m) {
  auto v = [](const v1::Vec3& p) {
    return "(" + FormatNumber(p.x()) + ", " + FormatNumber(p.y()) + ", " + FormatNumber(p.z()) + ")";
  };
  *ctx.out << "bounding box " << v(m.bounds_min()) << " to " << v(m.bounds_max()) << "\n";
}

// `mesh info FILE`: the server reads the file and describes it, storing
// nothing.
int RunMeshInfoFile(Context& ctx, const std::string& path) {
  std::ifstream probe(path, std::ios::binary | std::ios::ate);
  std::uint64_t size = static_cast<std::uint64_t>(std::max<std::streamoff>(0, probe.tellg()));
  ProgressPrinter progress(ctx);
  auto r = ctx.client->DescribeMeshFile(path, TransferProgress(&progress, "reading", size),
                                        ctx.Call());
  progress.Done();
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    Json j = MeshJson(*r);
    j["file"] = path;
    j["stored"] = false;
    PrintJson(ctx, j);
    return kExitOk;
  }
  *ctx.out << path << ": " << r->vertices() << " vertices, " << r->faces() << " triangles, "
           << r->components() << (r->components() == 1 ? " component, " : " components, ")
           << (r->closed() ? "closed" : "open") << ", "
           << (r->manifold() ? "manifold" : "non-manifold") << "\n";
  PrintBounds(ctx, *r);
  if (!r->closed())
    *ctx.out << "the mesh is open: inside/outside is not defined, so what needs them (extract, "
                "fix-external, align-to-mesh) refuses it; it can still be attached, shown and "
                "checked against\n";
  *ctx.out << "not stored (mesh upload or mesh attach stores it, as mesh " << r->id() << ")\n";
  return kExitOk;
}

int RunMeshInfo(Context& ctx, const ParsedArgs& a) {
  if (!a.Has("document") && a.positionals.size() == 1 && IsFile(a.positionals[0]))
    return RunMeshInfoFile(ctx, a.positionals[0]);
  v1::GetMeshRequest req;
  if (a.Has("document"))
    req.set_document(a.Get("document"));
  else if (a.positionals.empty())
    throw UsageError("mesh info: give MESH or --document DOC");
  if (!a.positionals.empty()) req.set_mesh(a.positionals[0]);
  auto r = ctx.client->GetMesh(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    Json j = MeshJson(*r);
    j["stored"] = true;
    PrintJson(ctx, j);
  } else {
    PrintMeshHuman(ctx, *r);
    PrintBounds(ctx, *r);
  }
  return kExitOk;
}

int RunExtract(Context& ctx, const ParsedArgs& a) {
  const std::string& arg = a.positionals[0];
  auto mesh =
      MeshArgument(ctx, arg, "extract: cannot read " + arg + " (give a mesh file or a mesh id)");
  if (!mesh.ok()) return Refused(ctx, mesh.error());
  v1::ExtractSkeletonRequest req;
  req.set_mesh(*mesh);
  if (a.Has("name")) req.set_name(a.Get("name"));
  v1::ExtractParams* p = req.mutable_params();
  auto num = [&](const char* name, auto set) {
    if (a.Has(name)) set(ParseDouble(a.Get(name), std::string("--") + name));
  };
  num("max-triangle-angle", [&](double v) { p->set_max_triangle_angle(v); });
  num("min-edge-length", [&](double v) { p->set_min_edge_length(v); });
  if (a.Has("max-iterations"))
    p->set_max_iterations(static_cast<std::uint32_t>(
        std::min<std::uint64_t>(ParseUint(a.Get("max-iterations"), "--max-iterations"), 0xffffffffu)));
  num("area-variation-factor", [&](double v) { p->set_area_variation_factor(v); });
  num("quality-speed-tradeoff", [&](double v) { p->set_quality_speed_tradeoff(v); });
  num("medially-centered-speed-tradeoff",
      [&](double v) { p->set_medially_centered_speed_tradeoff(v); });
  if (a.Has("no-medially-centered")) p->set_is_medially_centered(false);
  ProgressPrinter progress(ctx);
  ctx.cancel_commits_nothing = true;  // cancelling the extraction creates nothing
  auto r = ctx.client->ExtractSkeleton(req, [&](const v1::Progress& pr) { progress(pr); },
                                       ctx.Call());
  progress.Done();
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    Json j = ImportJson(*r);
    j["mesh"] = *mesh;
    PrintJson(ctx, j);
  } else {
    PrintImportHuman(ctx, *r, "extracted");
  }
  return kExitOk;
}

}  // namespace

std::vector<CommandSpec> MeshCommands() {
  std::vector<CommandSpec> c;
  c.push_back({"mesh upload", "FILE", "upload a mesh (OFF, OBJ, PLY, STL)", "", WithHelp({}), 1, 1,
               RunMeshUpload, nullptr});
  c.push_back({"mesh attach", "DOC MESH", "attach a mesh (an id, or a file to upload) to a document",
               "", WithHelp({}), 2, 2, RunMeshAttach, nullptr});
  c.push_back({"mesh detach", "DOC", "detach a document's mesh", "", WithHelp({}), 1, 1,
               RunMeshDetach, nullptr});
  c.push_back({"mesh info", "[MESH|FILE]",
               "a mesh's description: a stored mesh, or a local mesh file (read by the server, "
               "not stored)",
               "Triangles, components, closed, manifold and the bounding box. A FILE is sent to "
               "the server, which reads and describes it without storing it.",
               WithHelp({{"document", "DOC", "the mesh attached to DOC"}}), 0, 1, RunMeshInfo,
               nullptr});
  c.push_back({"extract", "MESHFILE", "a new document from a mesh by mean-curvature-flow skeletonization",
               "MESHFILE may also be the id of an uploaded mesh. Progress goes to stderr; Ctrl-C "
               "cancels and nothing is created. Unset parameters take CGAL's defaults.",
               WithHelp({{"name", "N", "the new document's name (default: the mesh's)"},
                          {"max-triangle-angle", "DEG", "default 110"},
                          {"min-edge-length", "L", "model units; default 0.002 x the bounding-box diagonal"},
                          {"max-iterations", "N", "default 500"},
                          {"area-variation-factor", "F", "default 0.0001"},
                          {"quality-speed-tradeoff", "W", "wH, default 0.1"},
                          {"medially-centered-speed-tradeoff", "W", "wM, default 0.2"},
                          {"no-medially-centered", "", "do not keep the skeleton medially centred"}}),
               1, 1, RunExtract, nullptr});
  return c;
}

}  // namespace skeletonlab::cli
