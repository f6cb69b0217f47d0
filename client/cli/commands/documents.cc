// Commands on documents: import, export, list, info, check, create, rename, delete.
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


int RunImport(Context& ctx, const ParsedArgs& a) {
  const std::string& path = a.positionals[0];
  RequireReadable(path);
  v1::ImportHeader h;
  if (a.Has("format")) h.set_format(ParseFormat(a.Get("format")));
  if (a.Has("name")) h.set_name(a.Get("name"));
  if (a.Has("weld-tolerance")) {
    double t = ParseDouble(a.Get("weld-tolerance"), "--weld-tolerance");
    if (t < 0) throw UsageError("--weld-tolerance: must be >= 0");
    h.set_weld_tolerance(t);
  }
  std::ifstream probe(path, std::ios::binary | std::ios::ate);
  std::uint64_t size = static_cast<std::uint64_t>(std::max<std::streamoff>(0, probe.tellg()));
  ProgressPrinter progress(ctx);
  auto r = ctx.client->ImportFile(path, h, TransferProgress(&progress, "uploading", size), ctx.Call());
  progress.Done();
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json)
    PrintJson(ctx, ImportJson(*r));
  else
    PrintImportHuman(ctx, *r, "imported " + path + " as");
  return kExitOk;
}

int RunExport(Context& ctx, const ParsedArgs& a) {
  const std::string& doc = a.positionals[0];
  const std::string& path = a.positionals[1];
  bool to_stdout = path == "-";
  if (to_stdout && ctx.json)
    throw UsageError("export: --json and FILE - both want stdout; give a file name");
  v1::ExportDocumentRequest req;
  req.set_id(doc);
  if (auto r = RevisionArg(a, "revision")) req.set_revision(*r);
  v1::SkeletonFormat f = a.Has("format") ? ParseFormat(a.Get("format")) : v1::FormatFromPath(path);
  if (f == v1::SKELETON_FORMAT_UNSPECIFIED) {
    if (!to_stdout)
      throw UsageError("export: cannot tell the format from " + path +
                       "; pass --format (one of skel, cg, cgr, cskel, polylines, swc, obj, json)");
    f = v1::JSON;
  }
  req.set_format(f);
  ProgressPrinter progress(ctx);
  auto r = ctx.client->ExportDocument(req, {}, ctx.Call());
  progress.Done();
  if (!r.ok()) return Refused(ctx, r.error());
  if (to_stdout) {
    std::cout.write(r->data.data(), static_cast<std::streamsize>(r->data.size()));
    std::cout.flush();
    if (!r->report.lost().empty()) {
      std::string lost;
      for (const std::string& l : r->report.lost()) lost += (lost.empty() ? "" : ", ") + l;
      *ctx.err << "note: the " << FormatName(f) << " format cannot hold: " << lost << "\n";
    }
    return kExitOk;
  }
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw UsageError("export: cannot write " + path);
    out.write(r->data.data(), static_cast<std::streamsize>(r->data.size()));
    if (!out) throw UsageError("export: writing " + path + " failed");
  }
  Json lost = Json::array();
  for (const std::string& l : r->report.lost()) lost.push_back(l);
  if (ctx.json) {
    PrintJson(ctx, Json{{"path", path},
                        {"document", doc},
                        {"format", FormatName(f)},
                        {"revision", r->report.revision()},
                        {"nodes", r->report.nodes()},
                        {"links", r->report.links()},
                        {"lost", lost},
                        {"bytes", r->data.size()}});
  } else {
    *ctx.out << "wrote " << path << " (" << FormatName(f) << ", revision " << r->report.revision()
             << "): " << Plural(r->report.nodes(), "node", "nodes") << ", "
             << Plural(r->report.links(), "link", "links") << ", "
             << Plural(r->data.size(), "byte", "bytes") << "\n";
    if (!lost.empty()) {
      std::string l;
      for (const auto& x : lost) l += (l.empty() ? "" : ", ") + x.get<std::string>();
      *ctx.out << "the format cannot hold: " << l << "\n";
    }
  }
  return kExitOk;
}

int RunList(Context& ctx, const ParsedArgs&) {
  auto r = ctx.client->ListAllDocuments(ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    Json docs = Json::array();
    for (const v1::Document& d : *r)
      docs.push_back(Json{{"id", d.id()},
                          {"name", d.name()},
                          {"revision", d.revision()},
                          {"nodes", d.nodes()},
                          {"links", d.links()},
                          {"mesh", d.mesh().empty() ? Json(nullptr) : Json(d.mesh())},
                          {"owner", d.owner()},
                          {"role", d.role()}});
    PrintJson(ctx, Json{{"documents", docs}});
    return kExitOk;
  }
  if (r->empty()) {
    *ctx.out << "no documents yet: `skeletonlab import FILE` makes one\n";
    return kExitOk;
  }
  std::vector<std::vector<std::string>> rows;
  for (const v1::Document& d : *r)
    rows.push_back({d.id(), d.name(), std::to_string(d.revision()), std::to_string(d.nodes()),
                    std::to_string(d.links()), d.mesh().empty() ? "-" : d.mesh().substr(0, 12),
                    d.owner()});
  PrintTable(*ctx.out, {"ID", "NAME", "REVISION", "NODES", "LINKS", "MESH", "OWNER"}, rows);
  return kExitOk;
}

void PrintDocumentHuman(Context& ctx, const v1::Document& d, std::uint64_t revision) {
  const v1::KindCounts& k = d.kinds();
  std::vector<std::vector<std::string>> rows = {
      {"document", d.id()},
      {"name", d.name()},
      {"revision", std::to_string(revision)},
      {"nodes", std::to_string(d.nodes()) + " (leaf " + std::to_string(k.leaf()) + ", joint " +
                    std::to_string(k.joint()) + ", branching " + std::to_string(k.branching()) +
                    ", articulation " + std::to_string(k.articulation()) + ", isolated " +
                    std::to_string(k.isolated()) + ")"},
      {"links", std::to_string(d.links())},
      {"branches", std::to_string(d.branches())},
      {"loops", std::to_string(d.loops())},
      {"components", std::to_string(d.components())},
      {"mesh", d.mesh().empty() ? "none" : d.mesh()},
      {"owner", d.owner() + (d.role().empty() ? "" : " (your role: " + d.role() + ")")},
  };
  // Nodes per SWC type ("0 undefined: 3613, 1 soma: 1") and per tag, locked nodes.
  std::string types, tags;
  for (const auto& [type, n] : SortedTypeCounts(d))
    types += (types.empty() ? "" : ", ") + NumberWithName(type, v1::NodeType_descriptor()) + ": " +
             std::to_string(n);
  for (const auto& [tag, n] : SortedTagCounts(d))
    tags += (tags.empty() ? "" : ", ") + tag + ": " + std::to_string(n);
  rows.push_back({"types", types.empty() ? "none" : types});
  rows.push_back({"tags", tags.empty() ? "none" : tags});
  rows.push_back({"locked", std::to_string(d.locked())});
  if (d.update_time_ms()) rows.push_back({"updated", FormatTime(d.update_time_ms())});
  for (const auto& r : rows) *ctx.out << r[0] << std::string(12 - r[0].size(), ' ') << r[1] << "\n";
}

int RunInfo(Context& ctx, const ParsedArgs& a) {
  v1::GetDocumentRequest req;
  req.set_id(a.positionals[0]);
  if (auto r = RevisionArg(a, "revision")) req.set_revision(*r);
  req.set_view(v1::BASIC);
  auto r = ctx.client->GetDocument(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  std::uint64_t revision = r->revision() ? r->revision() : r->document().revision();
  if (ctx.json) {
    Json j = DocumentJson(r->document());
    j["revision"] = revision;
    PrintJson(ctx, j);
  } else {
    PrintDocumentHuman(ctx, r->document(), revision);
  }
  return kExitOk;
}

int RunCheck(Context& ctx, const ParsedArgs& a) {
  v1::CheckDocumentRequest req;
  req.set_document(a.positionals[0]);
  if (auto r = RevisionArg(a, "revision")) req.set_revision(*r);
  auto r = ctx.client->CheckDocument(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    PrintJson(ctx, CheckJson(*r));
    return kExitOk;
  }
  const v1::CheckReport& c = *r;
  auto links = [](const auto& ls) {
    std::string s;
    int n = 0;
    for (const v1::Link& l : ls) {
      if (n++ == 10) {
        s += ", ...";
        break;
      }
      s += (s.empty() ? "" : ", ") + std::to_string(l.a()) + "-" + std::to_string(l.b());
    }
    return s;
  };
  auto ids = [](const auto& r) { return IdList(std::vector<std::uint64_t>(r.begin(), r.end()), 10); };
  std::vector<std::vector<std::string>> rows = {
      {"revision", std::to_string(c.revision())},
      {"nodes", std::to_string(c.nodes())},
      {"links", std::to_string(c.links())},
      {"leaves", std::to_string(c.kinds().leaf())},
      {"joints", std::to_string(c.kinds().joint())},
      {"branching nodes", std::to_string(c.kinds().branching())},
      {"articulations", std::to_string(c.kinds().articulation())},
      {"isolated nodes", std::to_string(c.kinds().isolated())},
      {"leaf-ending branches", std::to_string(c.leaf_ending_branches())},
      {"internal branches", std::to_string(c.internal_branches())},
      {"looping branches", std::to_string(c.looping_branches())},
      {"rings", std::to_string(c.ring_branches())},
      {"components", std::to_string(c.components())},
      {"loops", std::to_string(c.loops())},
      {"mesh", !c.mesh_attached() ? "none"
               : c.mesh_closed()    ? "closed"
                                    : "open: inside/outside is not defined"},
      {"nodes outside the mesh",
       c.has_mesh()        ? std::to_string(c.nodes_outside()) +
                          (c.outside_nodes_size() ? " (" + ids(c.outside_nodes()) + ")" : "")
       : c.mesh_attached() ? "- (the mesh is open: inside/outside is not defined)"
                           : "- (no mesh)"},
      {"distance to the surface",
       c.surface_distance_max() >= 0
           ? "mean " + FormatNumber(c.surface_distance_mean()) + ", largest " +
                 FormatNumber(c.surface_distance_max()) + " (node " +
                 std::to_string(c.farthest_from_surface()) + ")"
           : "- (no mesh)"},
      {"spurious candidates",
       std::to_string(c.spurious_candidates()) +
           (c.spurious_branches_size() ? " (" + links(c.spurious_branches()) + ")" : "")},
      {"intersecting leaf balls",
       std::to_string(c.intersecting_leaf_balls()) +
           (c.intersecting_leaves_size() ? " (" + ids(c.intersecting_leaves()) + ")" : "")},
      {"zero radii", std::to_string(c.zero_radii())},
      {"non-finite radii", std::to_string(c.non_finite_radii())},
      {"duplicate positions", std::to_string(c.duplicate_positions())},
      {"total length", FormatNumber(c.total_length())},
      {"centeredness",
       c.centeredness() >= 0
           ? FormatNumber(c.centeredness()) + " (largest " + FormatNumber(c.max_centeredness()) +
                 ", over " + Plural(c.centeredness_nodes(), "node", "nodes") + ")"
       : c.mesh_attached() ? "- (no section of the mesh closes around a node)"
                           : "- (no mesh)"},
      {"typed", c.typed() ? "yes" : "no (no node has an SWC type)"},
      {"somas", std::to_string(c.somas_size()) + (c.somas_size() ? " (" + ids(c.somas()) + ")" : "")},
  };
  // A typed skeleton's components should have one soma each: the others are
  // findings, named by their smallest node id.
  auto finding = [&](const auto& r) {
    if (!c.typed()) return std::string("- (untyped)");
    return std::to_string(r.size()) + (r.empty() ? "" : " (" + ids(r) + ")");
  };
  rows.push_back({"components without soma", finding(c.components_without_soma())});
  rows.push_back({"components with several somas", finding(c.components_with_several_somas())});
  PrintTable(*ctx.out, {"CHECK", "VALUE"}, rows);
  return kExitOk;
}

int RunCreate(Context& ctx, const ParsedArgs& a) {
  v1::CreateDocumentRequest req;
  req.set_name(a.Find("name").value_or("untitled"));
  auto r = ctx.client->CreateDocument(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    PrintJson(ctx, Json{{"document", r->id()},
                        {"name", r->name()},
                        {"revision", r->revision()},
                        {"nodes", r->nodes()},
                        {"links", r->links()},
                        {"components", r->components()}});
  } else {
    *ctx.out << "created document " << r->id() << " \"" << r->name()
             << "\" (empty; start it with `skeletonlab apply " << r->id()
             << " add-node --position X,Y,Z --radius R`)\n";
  }
  return kExitOk;
}

int RunRename(Context& ctx, const ParsedArgs& a) {
  v1::RenameDocumentRequest req;
  req.set_id(a.positionals[0]);
  req.set_name(a.positionals[1]);
  auto r = ctx.client->RenameDocument(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json)
    PrintJson(ctx, DocumentJson(*r));
  else
    *ctx.out << "renamed " << r->id() << " to \"" << r->name() << "\"\n";
  return kExitOk;
}

int RunDelete(Context& ctx, const ParsedArgs& a) {
  v1::DeleteDocumentRequest req;
  req.set_id(a.positionals[0]);
  auto r = ctx.client->DeleteDocument(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json)
    PrintJson(ctx, Json{{"deleted", req.id()}});
  else
    *ctx.out << "deleted " << req.id() << " with its history and comments\n";
  return kExitOk;
}

}  // namespace

std::vector<CommandSpec> DocumentCommands() {
  std::vector<CommandSpec> c;
  c.push_back({"import", "FILE", "import a skeleton file as a new document",
               "Formats: skel, cg, cgr, cskel, polylines, swc, obj, json (detected from the content "
               "and the file name when --format is not given).",
               WithHelp({{"format", "F", "the file's format"},
                          {"name", "N", "the document's name (default: the file name)"},
                          {"weld-tolerance", "T",
                           "polylines and OBJ: points closer than T are one node (model units)"}}),
               1, 1, RunImport, nullptr});
  c.push_back({"export", "DOC FILE", "write a document to a file (FILE - for stdout)",
               "The format comes from --format or FILE's extension.",
               WithHelp({{"format", "F", "skel, cg, cgr, cskel, polylines, swc, obj or json"},
                          {"revision", "R", "a past revision (default: the current one)"}}),
               2, 2, RunExport, nullptr});
  c.push_back({"list", "", "the documents you can see", "", WithHelp({}), 0, 0, RunList, nullptr});
  c.push_back({"info", "DOC", "a document's counts, kinds and mesh",
               "Also the nodes per SWC type (by number and name) and per tag, and how many\n"
               "nodes are locked.",
               WithHelp({{"revision", "R", "as of a past revision"}}), 1, 1, RunInfo, nullptr});
  c.push_back({"check", "DOC", "the quality report (read-only; uses the mesh when attached)",
               "With a mesh, centeredness is the mean, over the joints and leaves whose\n"
               "plane cuts a closed section of the mesh, of the node's distance from that\n"
               "section's centroid divided by its equivalent radius sqrt(area / pi): 0 is\n"
               "perfectly centred, 1 one section radius off. The node's radius plays no part.\n"
               "A typed skeleton (some node has an SWC type) should have one soma (a connected\n"
               "group of type-1 nodes) per component: components without one or with several\n"
               "are listed by their smallest node id, and each soma by its largest node.",
               WithHelp({{"revision", "R", "check a past revision"}}), 1, 1, RunCheck, nullptr});
  c.push_back({"create", "", "create an empty document", "",
               WithHelp({{"name", "N", "its name (default untitled)"}}), 0, 0, RunCreate, nullptr});
  c.push_back({"rename", "DOC NAME", "rename a document (not a revision)", "", WithHelp({}), 2, 2,
               RunRename, nullptr});
  c.push_back({"delete", "DOC", "delete a document with its history (owner only)", "",
               WithHelp({}), 1, 1, RunDelete, nullptr});
  return c;
}

}  // namespace skeletonlab::cli
