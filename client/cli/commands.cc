#include "commands.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "operations.h"
#include "output.h"

namespace skeletonlab::cli {
namespace {

using client::Error;
using client::Result;

// ---------------------------------------------------------------- helpers

void PrintJson(Context& ctx, const Json& j) { *ctx.out << j.dump(2) << std::endl; }

// Reports a refusal: the message on stderr (and the error object on stdout
// with --json). Cancellation by Ctrl-C gives exit status 130.
int Refused(Context& ctx, const Error& e) {
  if (e.code == grpc::StatusCode::CANCELLED && ctx.cancel && ctx.cancel->cancelled()) {
    *ctx.err << (ctx.cancel_commits_nothing
                     ? "cancelled; nothing was committed\n"
                     : "cancelled; the server may have completed the call before it heard "
                       "(check with skeletonlab log DOC)\n");
    return kExitCancelled;
  }
  if (ctx.json) PrintJson(ctx, ErrorJson(e));
  *ctx.err << ErrorText(e, ctx.address);
  return kExitRefused;
}

void RequireReadable(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError("cannot read " + path + ": no such file, or not readable");
}

bool IsFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return static_cast<bool>(in);
}

// A past revision to read (0: the current one, as in the API).
// --NAME R when given (revision 0 is the document's first), else nothing: the
// current revision.
std::optional<std::uint64_t> RevisionArg(const ParsedArgs& a, const std::string& name) {
  if (!a.Has(name)) return std::nullopt;
  return ParseUint(a.Get(name), "--" + name);
}

// Progress of long operations on stderr: one updating line on a terminal,
// a line per stage or tenth otherwise.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(Context& ctx) : ctx_(ctx) {}
  ~ProgressPrinter() { Done(); }

  void Update(const std::string& stage, double fraction, const std::string& message) {
    int tenth = fraction < 0 ? -1 : static_cast<int>(fraction * 10);
    std::string pct = fraction < 0 ? "" : " " + std::to_string(static_cast<int>(fraction * 100)) + "%";
    std::string text = stage + pct + (message.empty() ? "" : "  " + message);
    if (ctx_.err_is_tty) {
      std::string line = "\r" + text;
      if (text.size() < width_) line += std::string(width_ - text.size(), ' ');
      width_ = std::max(width_, text.size());
      *ctx_.err << line << std::flush;
      open_ = true;
    } else if (stage != stage_ || tenth != tenth_) {
      *ctx_.err << "progress: " << text << "\n" << std::flush;
    }
    stage_ = stage;
    tenth_ = tenth;
  }
  void operator()(const v1::Progress& p) { Update(p.stage(), p.fraction(), p.message()); }
  void Done() {
    if (open_) *ctx_.err << "\n" << std::flush;
    open_ = false;
  }

 private:
  Context& ctx_;
  std::string stage_;
  int tenth_ = -2;
  std::size_t width_ = 0;
  bool open_ = false;
};

// Transfers report progress only when they are big enough to take a while.
client::TransferCallback TransferProgress(ProgressPrinter* p, const std::string& what,
                                          std::uint64_t size) {
  if (size < (16u << 20)) return {};
  return [p, what](std::uint64_t done, std::uint64_t total) {
    p->Update(what, total ? static_cast<double>(done) / static_cast<double>(total) : -1, "");
  };
}

// ---------------------------------------------------------------- documents

void PrintImportHuman(Context& ctx, const v1::ImportDocumentResponse& r, const std::string& what) {
  const v1::Document& d = r.document();
  *ctx.out << what << " document " << d.id() << " \"" << d.name() << "\" at revision "
           << d.revision() << ": " << d.nodes() << " nodes, " << d.links() << " links, "
           << d.components() << (d.components() == 1 ? " component" : " components") << "\n";
  if (r.report().format() != v1::SKELETON_FORMAT_UNSPECIFIED)
    *ctx.out << "format: " << FormatName(r.report().format()) << "\n";
  if (!d.mesh().empty()) *ctx.out << "mesh: " << d.mesh() << "\n";
  for (const v1::ImportRepair& rep : r.report().repairs()) {
    *ctx.out << "repaired: " << rep.kind() << " x" << rep.count() << ": " << rep.message();
    if (rep.lines_size()) {
      *ctx.out << " (line";
      *ctx.out << (rep.lines_size() > 1 ? "s " : " ");
      for (int i = 0; i < rep.lines_size() && i < 10; ++i)
        *ctx.out << (i ? ", " : "") << rep.lines(i);
      if (rep.lines_size() > 10) *ctx.out << ", ...";
      *ctx.out << ")";
    }
    *ctx.out << "\n";
  }
}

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
  v1::SkeletonFormat f = a.Has("format") ? ParseFormat(a.Get("format")) : FormatFromPath(path);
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
             << "): " << r->report.nodes() << " nodes, " << r->report.links() << " links, "
             << r->data.size() << " bytes\n";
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
      {"nodes outside the mesh",
       c.has_mesh() ? std::to_string(c.nodes_outside()) +
                          (c.outside_nodes_size() ? " (" + ids(c.outside_nodes()) + ")" : "")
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
      {"centeredness", c.has_mesh() && c.centeredness() >= 0 ? FormatNumber(c.centeredness())
                                                             : "- (no mesh)"},
  };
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

// ---------------------------------------------------------------- meshes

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
  if (ctx.json)
    PrintJson(ctx, MeshJson(*r));
  else
    PrintMeshHuman(ctx, *r);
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

int RunMeshInfo(Context& ctx, const ParsedArgs& a) {
  v1::GetMeshRequest req;
  if (a.Has("document"))
    req.set_document(a.Get("document"));
  else if (a.positionals.empty())
    throw UsageError("mesh info: give MESH or --document DOC");
  if (!a.positionals.empty()) req.set_mesh(a.positionals[0]);
  auto r = ctx.client->GetMesh(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json)
    PrintJson(ctx, MeshJson(*r));
  else
    PrintMeshHuman(ctx, *r);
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

// ---------------------------------------------------------------- editing

const std::vector<OptionSpec>& BatchOptions() {
  static const std::vector<OptionSpec> kOptions = {
      {"expect-revision", "R", "refuse (ABORTED) unless the document is at revision R"},
      {"dry-run", "", "compute the effect without committing it"},
      {"request-id", "ID", "a retry with the same id returns the first result"},
      {"merge-key", "K", "consecutive edits with the same key are one undo step"},
  };
  return kOptions;
}

void SetBatchOptions(const ParsedArgs& a, v1::ApplyCommandsRequest* req) {
  if (a.Has("expect-revision"))
    req->set_expected_revision(ParseUint(a.Get("expect-revision"), "--expect-revision"));
  if (a.Has("dry-run")) req->set_validate_only(ParseBool(a.Get("dry-run"), "--dry-run"));
  if (a.Has("request-id")) req->set_request_id(a.Get("request-id"));
  if (a.Has("merge-key")) req->set_merge_key(a.Get("merge-key"));
}

int SendBatch(Context& ctx, const v1::ApplyCommandsRequest& req, bool long_running, bool single) {
  ProgressPrinter progress(ctx);
  ctx.cancel_commits_nothing = long_running;
  Result<v1::ApplyCommandsResponse> r =
      long_running ? ctx.client->ApplyCommandsWithProgress(
                         req, [&](const v1::Progress& p) { progress(p); }, ctx.Call())
                   : ctx.client->ApplyCommands(req, ctx.Call());
  progress.Done();
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    Json j{{"document", req.document()}, {"revision", r->revision()}, {"committed", r->committed()}};
    AddDeltaJson(r->delta(), &j);
    if (single && r->reports_size() == 1) j["report"] = ReportJson(r->reports(0));
    Json reports = Json::array();
    for (const v1::OpReport& rep : r->reports()) reports.push_back(ReportJson(rep));
    j["reports"] = std::move(reports);
    PrintJson(ctx, j);
    return kExitOk;
  }
  if (req.validate_only())
    *ctx.out << "dry run, nothing committed (the document stays at revision " << r->revision()
             << "): ";
  else if (!r->committed())
    *ctx.out << "nothing changed (revision " << r->revision() << "): ";
  else
    *ctx.out << "revision " << r->revision() << ": ";
  *ctx.out << DeltaSummary(r->delta()) << "\n";
  for (const v1::OpReport& rep : r->reports()) {
    if (!rep.summary().empty()) *ctx.out << rep.op() << ": " << rep.summary() << "\n";
    for (const v1::NamedValue& v : rep.values())
      *ctx.out << "  " << v.name() << " = " << FormatNumber(v.value()) << "\n";
    if (rep.nodes_size())
      *ctx.out << "  nodes: "
               << IdList(std::vector<std::uint64_t>(rep.nodes().begin(), rep.nodes().end()), 30)
               << "\n";
    if (rep.branches_size()) {
      *ctx.out << "  branches:";
      int n = 0;
      for (const v1::Link& l : rep.branches()) {
        if (n++ == 30) {
          *ctx.out << " ...";
          break;
        }
        *ctx.out << " " << l.a() << "-" << l.b();
      }
      *ctx.out << "\n";
    }
  }
  return kExitOk;
}

int RunApply(Context& ctx, const std::vector<std::string>& raw) {
  // apply [--help] | apply DOC OP [options]
  std::vector<std::string> positional;
  bool help = false;
  for (const std::string& s : raw) {
    if (s == "--help") help = true;
  }
  for (const std::string& s : raw) {
    if (s.rfind("--", 0) == 0) break;
    positional.push_back(s);
  }
  const OpSpec* op = nullptr;
  if (positional.size() >= 2) op = FindOperation(positional[1]);
  else if (positional.size() == 1) op = FindOperation(positional[0]);
  if (help) {
    if (op) {
      *ctx.out << OperationHelp(*op);
    } else {
      *ctx.out << "usage: skeletonlab apply DOC OP [options]\n\noperations (`skeletonlab apply DOC OP "
                  "--help` lists an operation's options):\n"
               << OperationList();
    }
    return kExitOk;
  }
  if (positional.size() < 2)
    throw UsageError("apply: needs DOC and OP (see skeletonlab apply --help)");
  if (positional.size() > 2)
    throw UsageError("apply: unexpected argument '" + positional[2] + "' (options start with --)");
  if (!op)
    throw UsageError("apply: unknown operation '" + positional[1] +
                     "' (skeletonlab apply --help lists them)");
  std::vector<OptionSpec> specs = OptionSpecs(*op);
  for (const OptionSpec& s : BatchOptions()) specs.push_back(s);
  std::vector<std::string> rest(raw.begin() + 2, raw.end());
  ParsedArgs a = ParseArgs(rest, specs, "apply " + op->name);
  if (!a.positionals.empty())
    throw UsageError("apply " + op->name + ": unexpected argument '" + a.positionals[0] + "'");
  v1::ApplyCommandsRequest req;
  req.set_document(positional[0]);
  try {
    *req.add_commands() = BuildCommand(*op, a);
  } catch (const UsageError& e) {
    throw UsageError("apply " + op->name + ": " + e.what() + " (see apply DOC " + op->name +
                     " --help)");
  }
  SetBatchOptions(a, &req);
  return SendBatch(ctx, req, op->long_running, true);
}

int RunRecipe(Context& ctx, const ParsedArgs& a) {
  const std::string& path = a.positionals[1];
  std::string text;
  if (path == "-") {
    std::ostringstream s;
    s << std::cin.rdbuf();
    text = s.str();
  } else {
    RequireReadable(path);
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  nlohmann::json recipe;
  try {
    recipe = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw UsageError("run: " + path + " is not valid JSON: " + e.what());
  }
  if (recipe.is_object() && recipe.contains("operations")) recipe = recipe["operations"];
  if (!recipe.is_array())
    throw UsageError("run: " + path +
                     " must hold a JSON list of operations, such as "
                     "[{\"op\": \"remove-spurious\"}, {\"op\": \"resample\", \"all\": true, \"count\": 8}]");
  if (recipe.empty()) throw UsageError("run: " + path + " holds no operations");
  v1::ApplyCommandsRequest req;
  req.set_document(a.positionals[0]);
  bool long_running = false;
  for (std::size_t i = 0; i < recipe.size(); ++i) {
    const OpSpec* op = nullptr;
    *req.add_commands() =
        BuildCommandFromJson(recipe[i], "operation " + std::to_string(i + 1), &op);
    long_running = long_running || (op && op->long_running);
  }
  SetBatchOptions(a, &req);
  return SendBatch(ctx, req, long_running, false);
}

int UndoRedo(Context& ctx, const ParsedArgs& a, bool undo) {
  v1::UndoRequest req;
  req.set_document(a.positionals[0]);
  if (a.Has("expect-revision"))
    req.set_expected_revision(ParseUint(a.Get("expect-revision"), "--expect-revision"));
  auto r = undo ? ctx.client->Undo(req, ctx.Call()) : ctx.client->Redo(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    Json j{{"revision", r->revision()}, {"step_revision", r->step_revision()}, {"op", r->op()}};
    AddDeltaJson(r->delta(), &j);
    PrintJson(ctx, j);
  } else {
    *ctx.out << "revision " << r->revision() << ": " << (undo ? "undid " : "redid ") << r->op()
             << " of revision " << r->step_revision() << "; " << DeltaSummary(r->delta()) << "\n";
  }
  return kExitOk;
}

// ---------------------------------------------------------------- history

int RunLog(Context& ctx, const ParsedArgs& a) {
  std::uint64_t limit = a.Has("limit") ? ParseUint(a.Get("limit"), "--limit") : 20;
  v1::ListRevisionsRequest req;
  req.set_document(a.positionals[0]);
  std::vector<v1::Revision> revisions;
  for (;;) {
    std::uint64_t want = limit == 0 ? 1000 : std::min<std::uint64_t>(1000, limit - revisions.size());
    req.set_page_size(static_cast<std::uint32_t>(want));
    auto r = ctx.client->ListRevisions(req, ctx.Call());
    if (!r.ok()) return Refused(ctx, r.error());
    for (const v1::Revision& rev : r->revisions()) revisions.push_back(rev);
    if (limit != 0 && revisions.size() >= limit) {
      revisions.resize(limit);
      break;
    }
    if (r->next_page_token().empty()) break;
    req.set_page_token(r->next_page_token());
  }
  if (ctx.json) {
    Json list = Json::array();
    for (const v1::Revision& r : revisions) list.push_back(RevisionJson(r));
    PrintJson(ctx, Json{{"document", req.document()}, {"revisions", list}});
    return kExitOk;
  }
  std::vector<std::vector<std::string>> rows;
  for (const v1::Revision& r : revisions)
    rows.push_back({std::to_string(r.revision()), FormatTime(r.time_ms()), r.author(), r.kind(),
                    r.op(), r.summary()});
  PrintTable(*ctx.out, {"REVISION", "TIME", "AUTHOR", "KIND", "OP", "SUMMARY"}, rows);
  return kExitOk;
}

int RunRestore(Context& ctx, const ParsedArgs& a) {
  v1::RestoreRevisionRequest req;
  req.set_document(a.positionals[0]);
  req.set_revision(ParseUint(a.positionals[1], "REVISION"));
  auto r = ctx.client->RestoreRevision(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    Json j{{"revision", r->revision()}, {"restored", req.revision()}};
    AddDeltaJson(r->delta(), &j);
    PrintJson(ctx, j);
  } else {
    *ctx.out << "revision " << r->revision() << ": restored revision " << req.revision() << "; "
             << DeltaSummary(r->delta()) << "\n";
  }
  return kExitOk;
}

int RunWatch(Context& ctx, const ParsedArgs& a) {
  v1::WatchRequest req;
  req.set_id(a.positionals[0]);
  req.set_from_revision(RevisionArg(a, "from").value_or(0));
  bool skeleton = a.Has("skeleton");
  req.set_include_skeleton(skeleton);
  std::uint64_t count = a.Has("count") ? ParseUint(a.Get("count"), "--count") : 0;
  bool heartbeats = a.Has("heartbeats");
  std::vector<std::string> only;
  if (a.Has("only")) {
    static const std::vector<std::string> kKinds = {"snapshot", "change", "presence", "comment",
                                                    "heartbeat"};
    std::string list = a.Get("only");
    std::size_t i = 0;
    while (i <= list.size()) {
      std::size_t j = std::min(list.find(',', i), list.size());
      only.push_back(kKinds[ParseChoice(list.substr(i, j - i), kKinds, "--only")]);
      i = j + 1;
    }
    if (std::find(only.begin(), only.end(), "heartbeat") != only.end()) heartbeats = true;
  }
  std::unique_ptr<client::WatchStream> stream = ctx.client->Watch(req, ctx.Call());
  v1::WatchEvent e;
  std::uint64_t printed = 0;
  bool done = false;
  while (!done && stream->Read(&e)) {
    if (e.has_heartbeat() && !heartbeats) continue;
    if (!only.empty()) {
      std::string kind = e.has_snapshot()   ? "snapshot"
                         : e.has_change()   ? "change"
                         : e.has_presence() ? "presence"
                         : e.has_comment()  ? "comment"
                                            : "heartbeat";
      if (std::find(only.begin(), only.end(), kind) == only.end()) continue;
    }
    if (ctx.json)
      *ctx.out << WatchEventJson(e).dump() << std::endl;
    else
      *ctx.out << WatchEventLine(e) << std::endl;
    if (count && ++printed >= count) done = true;
  }
  if (done) {
    stream->Cancel();
    while (stream->Read(&e)) {
    }
    stream->Finish().ok();
    return kExitOk;
  }
  Result<void> end = stream->Finish();
  if (ctx.cancel->cancelled()) return kExitOk;  // Ctrl-C is how a watch normally ends
  if (!end.ok()) return Refused(ctx, end.error());
  *ctx.err << "the server ended the change feed\n";
  return kExitRefused;
}

// ---------------------------------------------------------------- collaboration

int RunSelect(Context& ctx, const ParsedArgs& a) {
  const std::string& doc = a.positionals[0];
  v1::SelectionHistoryRequest hist;
  hist.set_document(doc);
  Result<v1::Selection> r = Error::Make(grpc::StatusCode::INTERNAL, "no selection call");
  int targets = a.Has("nodes") + (a.Has("branches") || a.Has("branch")) + a.Has("kind") +
                a.Has("all") + a.Has("all-branches") + a.Has("none");
  int history = a.Has("undo") + a.Has("redo");
  int modes = a.Has("add") + a.Has("remove") + a.Has("toggle");
  if (history > 1 || (history && (targets || modes)))
    throw UsageError("select: --undo and --redo go alone");
  if (targets > 1)
    throw UsageError("select: give one target: --nodes, --branch, --kind, --all, --all-branches "
                     "or --none");
  if (modes > 1) throw UsageError("select: give one of --add, --remove, --toggle");
  if (a.Has("branch-nodes") && !(a.Has("branches") || a.Has("branch")))
    throw UsageError("select: --branch-nodes goes with --branch");
  if (modes && !targets) throw UsageError("select: --add/--remove/--toggle need a target");
  if (a.Has("undo")) {
    r = ctx.client->UndoSelection(hist, ctx.Call());
  } else if (a.Has("redo")) {
    r = ctx.client->RedoSelection(hist, ctx.Call());
  } else if (!targets) {
    r = ctx.client->GetSelection(hist, ctx.Call());
  } else {
    v1::SetSelectionRequest req;
    req.set_document(doc);
    req.set_mode(a.Has("add")      ? v1::SetSelectionRequest::ADD
                 : a.Has("remove") ? v1::SetSelectionRequest::REMOVE
                 : a.Has("toggle") ? v1::SetSelectionRequest::TOGGLE
                                   : v1::SetSelectionRequest::REPLACE);
    for (const std::string& v : a.All("nodes"))
      for (std::uint64_t id : ParseIds(v, "--nodes")) req.add_nodes(id);
    for (const char* name : {"branch", "branches"})
      for (const std::string& v : a.All(name))
        for (auto [x, y] : ParseLinks(v, std::string("--") + name)) {
          v1::Link* l = req.add_branches();
          l->set_a(x);
          l->set_b(y);
        }
    req.set_branch_nodes(a.Has("branch-nodes"));
    if (a.Has("kind")) {
      static const v1::NodeKind kKinds[] = {v1::NODE_KIND_LEAF, v1::NODE_KIND_JOINT,
                                            v1::NODE_KIND_BRANCHING, v1::NODE_KIND_ARTICULATION,
                                            v1::NODE_KIND_ISOLATED};
      req.set_kind(kKinds[ParseChoice(a.Get("kind"),
                                      {"leaf", "joint", "branching", "articulation", "isolated"},
                                      "--kind")]);
    }
    req.set_all(a.Has("all"));
    req.set_all_branches(a.Has("all-branches"));
    req.set_none(a.Has("none"));
    r = ctx.client->SetSelection(req, ctx.Call());
  }
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    PrintJson(ctx, SelectionJson(*r));
  } else {
    std::vector<std::uint64_t> nodes(r->nodes().begin(), r->nodes().end());
    *ctx.out << r->user() << " selects " << nodes.size() << (nodes.size() == 1 ? " node" : " nodes");
    if (!nodes.empty()) *ctx.out << " (" << IdList(nodes, 30) << ")";
    *ctx.out << " and " << r->branches_size() << (r->branches_size() == 1 ? " branch" : " branches");
    if (r->branches_size()) {
      *ctx.out << " (";
      int n = 0;
      for (const v1::Link& l : r->branches()) *ctx.out << (n++ ? ", " : "") << l.a() << "-" << l.b();
      *ctx.out << ")";
    }
    *ctx.out << "\n";
  }
  return kExitOk;
}

std::string Anchor(const v1::Comment& c) {
  if (c.has_node()) return "node " + std::to_string(c.node());
  if (c.has_branch() && (c.branch().a() || c.branch().b()))
    return "branch " + std::to_string(c.branch().a()) + "-" + std::to_string(c.branch().b());
  return "document";
}

int RunComment(Context& ctx, const ParsedArgs& a) {
  const std::string& doc = a.positionals[0];
  int actions = a.Has("edit") + a.Has("resolve") + a.Has("reopen") + a.Has("delete");
  if (actions > 1) throw UsageError("comment: give one of --edit, --resolve, --reopen, --delete");
  if (a.Has("node") && a.Has("branch")) throw UsageError("comment: give --node or --branch, not both");
  if (actions && (a.Has("node") || a.Has("branch")))
    throw UsageError("comment: --node and --branch anchor a new comment only");
  Result<v1::Comment> r = Error::Make(grpc::StatusCode::INTERNAL, "no comment call");
  if (a.Has("delete")) {
    v1::DeleteCommentRequest req;
    req.set_document(doc);
    req.set_comment(a.Get("delete"));
    auto d = ctx.client->DeleteComment(req, ctx.Call());
    if (!d.ok()) return Refused(ctx, d.error());
    if (ctx.json)
      PrintJson(ctx, Json{{"deleted", req.comment()}});
    else
      *ctx.out << "deleted comment " << req.comment() << "\n";
    return kExitOk;
  }
  if (a.Has("resolve") || a.Has("reopen")) {
    if (a.Has("text")) throw UsageError("comment: --text goes with a new comment or --edit");
    v1::ResolveCommentRequest req;
    req.set_document(doc);
    req.set_comment(a.Has("resolve") ? a.Get("resolve") : a.Get("reopen"));
    req.set_resolved(a.Has("resolve"));
    r = ctx.client->ResolveComment(req, ctx.Call());
  } else {
    if (!a.Has("text")) throw UsageError("comment: needs --text TEXT");
    if (a.Has("edit")) {
      v1::EditCommentRequest req;
      req.set_document(doc);
      req.set_comment(a.Get("edit"));
      req.set_text(a.Get("text"));
      r = ctx.client->EditComment(req, ctx.Call());
    } else {
      v1::AddCommentRequest req;
      req.set_document(doc);
      req.set_text(a.Get("text"));
      if (a.Has("node")) req.set_node(ParseId(a.Get("node"), "--node"));
      if (a.Has("branch")) {
        auto [x, y] = ParseLink(a.Get("branch"), "--branch");
        req.mutable_branch()->set_a(x);
        req.mutable_branch()->set_b(y);
      }
      r = ctx.client->AddComment(req, ctx.Call());
    }
  }
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json)
    PrintJson(ctx, CommentJson(*r));
  else
    *ctx.out << "comment " << r->id() << " on " << Anchor(*r) << " by " << r->author()
             << (r->resolved() ? " (resolved)" : "") << ": " << r->text() << "\n";
  return kExitOk;
}

int RunComments(Context& ctx, const ParsedArgs& a) {
  v1::ListCommentsRequest req;
  req.set_document(a.positionals[0]);
  req.set_include_resolved(a.Has("all"));
  auto r = ctx.client->ListComments(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    Json list = Json::array();
    for (const v1::Comment& c : r->comments()) list.push_back(CommentJson(c));
    PrintJson(ctx, Json{{"document", req.document()}, {"comments", list}});
    return kExitOk;
  }
  if (r->comments().empty()) {
    *ctx.out << (a.Has("all") ? "no comments\n" : "no open comments (--all shows resolved ones)\n");
    return kExitOk;
  }
  std::vector<std::vector<std::string>> rows;
  for (const v1::Comment& c : r->comments())
    rows.push_back({c.id(), c.author(), Anchor(c), c.resolved() ? "resolved" : "open",
                    FormatTime(c.update_time_ms()), c.text()});
  PrintTable(*ctx.out, {"ID", "AUTHOR", "ANCHOR", "STATE", "UPDATED", "TEXT"}, rows);
  return kExitOk;
}

int RunShare(Context& ctx, const ParsedArgs& a) {
  static const std::vector<std::string> kRoles = {"editor", "viewer", "none"};
  std::size_t role = ParseChoice(a.positionals[2], kRoles, "ROLE");
#if !SKELETONLAB_API_HAS_SHARE
  (void)role;
  Error e = Error::Make(grpc::StatusCode::UNIMPLEMENTED,
                        "sharing is not supported by this server: its API has no "
                        "DocumentService.ShareDocument method");
  e.reason = "NOT_SUPPORTED";
  if (ctx.json) PrintJson(ctx, ErrorJson(e));
  *ctx.err << "error: " << e.CodeName() << ": " << e.message << "\n";
  return kExitRefused;
#else
  v1::ShareDocumentRequest req;
  req.set_id(a.positionals[0]);
  req.set_user(a.positionals[1]);
  req.set_role(role == 2 ? "" : kRoles[role]);  // none revokes
  auto r = ctx.client->ShareDocument(req, ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  if (ctx.json) {
    Json shares = Json::array();
    for (const v1::DocumentShare& sh : r->shares())
      shares.push_back(Json{{"user", sh.user()}, {"role", sh.role()}});
    PrintJson(ctx, Json{{"document", req.id()},
                        {"user", req.user()},
                        {"role", req.role().empty() ? Json(nullptr) : Json(req.role())},
                        {"shares", shares}});
    return kExitOk;
  }
  if (req.role().empty())
    *ctx.out << "revoked " << req.user() << "'s access to " << req.id() << "\n";
  else
    *ctx.out << "shared " << req.id() << " with " << req.user() << " as " << req.role() << "\n";
  std::vector<std::vector<std::string>> rows;
  for (const v1::DocumentShare& sh : r->shares()) rows.push_back({sh.user(), sh.role()});
  if (!rows.empty()) PrintTable(*ctx.out, {"USER", "ROLE"}, rows);
  return kExitOk;
#endif
}

int RunHealth(Context& ctx, const ParsedArgs& a) {
  auto r = ctx.client->CheckHealth(a.Find("service").value_or(""), ctx.Call());
  if (!r.ok()) return Refused(ctx, r.error());
  std::string status = client::HealthStatusName(*r);
  if (ctx.json)
    PrintJson(ctx, Json{{"status", status}, {"server", ctx.address}});
  else
    *ctx.out << ctx.address << ": " << status << "\n";
  return *r == client::HealthStatus::kServing ? kExitOk : kExitRefused;
}

std::vector<CommandSpec> MakeCommands() {
  std::vector<CommandSpec> c;
  const OptionSpec kHelp{"help", "", "this text"};
  auto with_help = [&](std::vector<OptionSpec> o) {
    o.push_back(kHelp);
    return o;
  };
  c.push_back({"import", "FILE", "import a skeleton file as a new document",
               "Formats: skel, cg, cgr, cskel, polylines, swc, obj, json (detected from the content "
               "and the file name when --format is not given).",
               with_help({{"format", "F", "the file's format"},
                          {"name", "N", "the document's name (default: the file name)"},
                          {"weld-tolerance", "T",
                           "polylines and OBJ: points closer than T are one node (model units)"}}),
               1, 1, RunImport, nullptr});
  c.push_back({"export", "DOC FILE", "write a document to a file (FILE - for stdout)",
               "The format comes from --format or FILE's extension.",
               with_help({{"format", "F", "skel, cg, cgr, cskel, polylines, swc, obj or json"},
                          {"revision", "R", "a past revision (default: the current one)"}}),
               2, 2, RunExport, nullptr});
  c.push_back({"list", "", "the documents you can see", "", with_help({}), 0, 0, RunList, nullptr});
  c.push_back({"info", "DOC", "a document's counts, kinds and mesh", "",
               with_help({{"revision", "R", "as of a past revision"}}), 1, 1, RunInfo, nullptr});
  c.push_back({"check", "DOC", "the quality report (read-only; uses the mesh when attached)", "",
               with_help({{"revision", "R", "check a past revision"}}), 1, 1, RunCheck, nullptr});
  c.push_back({"create", "", "create an empty document", "",
               with_help({{"name", "N", "its name (default untitled)"}}), 0, 0, RunCreate, nullptr});
  c.push_back({"rename", "DOC NAME", "rename a document (not a revision)", "", with_help({}), 2, 2,
               RunRename, nullptr});
  c.push_back({"delete", "DOC", "delete a document with its history (owner only)", "",
               with_help({}), 1, 1, RunDelete, nullptr});
  c.push_back({"mesh upload", "FILE", "upload a mesh (OFF, OBJ, PLY, STL)", "", with_help({}), 1, 1,
               RunMeshUpload, nullptr});
  c.push_back({"mesh attach", "DOC MESH", "attach a mesh (an id, or a file to upload) to a document",
               "", with_help({}), 2, 2, RunMeshAttach, nullptr});
  c.push_back({"mesh detach", "DOC", "detach a document's mesh", "", with_help({}), 1, 1,
               RunMeshDetach, nullptr});
  c.push_back({"mesh info", "[MESH]", "a stored mesh's description", "",
               with_help({{"document", "DOC", "the mesh attached to DOC"}}), 0, 1, RunMeshInfo,
               nullptr});
  c.push_back({"extract", "MESHFILE", "a new document from a mesh by mean-curvature-flow skeletonization",
               "MESHFILE may also be the id of an uploaded mesh. Progress goes to stderr; Ctrl-C "
               "cancels and nothing is created. Unset parameters take CGAL's defaults.",
               with_help({{"name", "N", "the new document's name (default: the mesh's)"},
                          {"max-triangle-angle", "DEG", "default 110"},
                          {"min-edge-length", "L", "model units; default 0.002 x the bounding-box diagonal"},
                          {"max-iterations", "N", "default 500"},
                          {"area-variation-factor", "F", "default 0.0001"},
                          {"quality-speed-tradeoff", "W", "wH, default 0.1"},
                          {"medially-centered-speed-tradeoff", "W", "wM, default 0.2"},
                          {"no-medially-centered", "", "do not keep the skeleton medially centred"}}),
               1, 1, RunExtract, nullptr});
  c.push_back({"apply", "DOC OP [options]", "apply one operation (apply --help lists them)", "", {},
               0, 0, nullptr, RunApply});
  c.push_back({"undo", "DOC", "undo your latest step on a document", "",
               with_help({{"expect-revision", "R", "refuse unless the document is at revision R"}}),
               1, 1, [](Context& x, const ParsedArgs& a) { return UndoRedo(x, a, true); }, nullptr});
  c.push_back({"redo", "DOC", "redo your latest undone step", "",
               with_help({{"expect-revision", "R", "refuse unless the document is at revision R"}}),
               1, 1, [](Context& x, const ParsedArgs& a) { return UndoRedo(x, a, false); }, nullptr});
  c.push_back({"log", "DOC", "the document's revisions, newest first", "",
               with_help({{"limit", "N", "at most N revisions (default 20; 0 for all)"}}), 1, 1,
               RunLog, nullptr});
  c.push_back({"restore", "DOC REVISION", "make an old revision current (as a new revision)", "",
               with_help({}), 2, 2, RunRestore, nullptr});
  c.push_back({"watch", "DOC", "print the document's events as they happen (Ctrl-C stops)",
               "The first event is a snapshot (or, with --from, the changes after R while the "
               "server still has them). With --json, one JSON object per line.",
               with_help({{"from", "R", "resume after revision R"},
                          {"count", "N", "stop after N events"},
                          {"heartbeats", "", "print heartbeats too"},
                          {"only", "KINDS",
                           "only these events: snapshot, change, presence, comment, heartbeat "
                           "(comma-separated)"},
                          {"skeleton", "", "include the nodes and links in snapshots"}}),
               1, 1, RunWatch, nullptr});
  c.push_back({"select", "DOC [target] [--add|--remove|--toggle]",
               "set, change or show your selection (no target: show it)", "",
               with_help({{"nodes", "IDS", "these nodes", true},
                          {"branch", "A-B[,C-D...]", "these branches", true},
                          {"branches", "A-B[,C-D...]", "the same as --branch", true},
                          {"branch-nodes", "", "with --branch: select the branches' nodes"},
                          {"kind", "K", "every leaf, joint, branching, articulation or isolated node"},
                          {"all", "", "every node"},
                          {"all-branches", "", "every branch"},
                          {"none", "", "clear the selection"},
                          {"add", "", "add to the selection"},
                          {"remove", "", "remove from the selection"},
                          {"toggle", "", "toggle in the selection"},
                          {"undo", "", "undo your last selection change"},
                          {"redo", "", "redo it"}}),
               1, 1, RunSelect, nullptr});
  c.push_back({"comment", "DOC [--node ID | --branch A-B] --text TEXT",
               "add a review comment (or edit, resolve, reopen, delete one)", "",
               with_help({{"node", "ID", "anchor the comment to a node"},
                          {"branch", "A-B", "anchor it to a branch"},
                          {"text", "TEXT", "the comment"},
                          {"edit", "COMMENT", "change the text of comment COMMENT"},
                          {"resolve", "COMMENT", "mark it resolved"},
                          {"reopen", "COMMENT", "mark it open again"},
                          {"delete", "COMMENT", "delete it"}}),
               1, 1, RunComment, nullptr});
  c.push_back({"comments", "DOC", "the document's open comments", "",
               with_help({{"all", "", "include resolved comments"}}), 1, 1, RunComments, nullptr});
  c.push_back({"share", "DOC USER ROLE", "share a document as editor or viewer (owner only)",
               "ROLE is editor (may edit), viewer (may read, watch, select and comment) or none\n"
               "(revokes USER's access). Roles restrict only on a server with authentication.",
               with_help({}), 3, 3, RunShare, nullptr});
  c.push_back({"run", "DOC RECIPE.json", "apply a JSON list of operations as one batch",
               "RECIPE.json (or - for stdin) holds a list such as\n"
               "  [{\"op\": \"remove-spurious\", \"scale\": 1.2},\n"
               "   {\"op\": \"resample\", \"all\": true, \"count\": 8},\n"
               "   {\"op\": \"move\", \"nodes\": [3, 5], \"translation\": [0, 0, 1]}]\n"
               "whose keys are the options of `apply DOC OP --help`. All of it commits as one\n"
               "revision and one undo step, or nothing does.",
               with_help(BatchOptions()), 2, 2, RunRecipe, nullptr});
  c.push_back({"health", "", "the server's health (grpc.health.v1): SERVING or NOT_SERVING", "",
               with_help({{"service", "NAME", "a service's health (default: the server's)"}}), 0, 0,
               RunHealth, nullptr});
  return c;
}

}  // namespace

const std::vector<CommandSpec>& Commands() {
  static const std::vector<CommandSpec> kCommands = MakeCommands();
  return kCommands;
}

const CommandSpec* FindCommand(const std::vector<std::string>& words, std::size_t* consumed) {
  if (words.empty()) return nullptr;
  if (words.size() >= 2) {
    std::string two = words[0] + " " + words[1];
    for (const CommandSpec& c : Commands())
      if (c.name == two) {
        *consumed = 2;
        return &c;
      }
  }
  for (const CommandSpec& c : Commands())
    if (c.name == words[0]) {
      *consumed = 1;
      return &c;
    }
  return nullptr;
}

std::string CommandHelp(const CommandSpec& c) {
  std::string out = "usage: skeletonlab " + c.name + (c.args.empty() ? "" : " " + c.args) +
                    (c.options.size() > 1 ? " [options]" : "") + "\n\n" + c.summary + ".\n";
  if (!c.details.empty()) out += "\n" + c.details + "\n";
  if (!c.options.empty()) out += "\noptions:\n" + FormatOptions(c.options);
  return out;
}

std::string GeneralHelp() {
  std::string out =
      "usage: skeletonlab [global options] COMMAND [arguments] [options]\n\n"
      "The command-line client of skeletonlab-server: import, inspect, edit and watch\n"
      "curve-skeleton documents. Documents are named by their id (skeletonlab list).\n\n"
      "commands:\n";
  std::size_t width = 0;
  for (const CommandSpec& c : Commands()) width = std::max(width, c.name.size());
  for (const CommandSpec& c : Commands())
    out += "  " + c.name + std::string(width + 2 - c.name.size(), ' ') + c.summary + "\n";
  out +=
      "\nglobal options (anywhere on the line):\n"
      "  --server ADDR     host:port or unix:PATH (default $SKELETONLAB_SERVER, else 127.0.0.1:50051)\n"
      "  --token T         access token (default $SKELETONLAB_TOKEN)\n"
      "  --user NAME       act as NAME on a server without authentication\n"
      "  --json            print one JSON object on stdout (watch: one per line)\n"
      "  --tls             use TLS with the system's root certificates\n"
      "  --tls-ca FILE     use TLS, trusting the CA certificates in FILE (PEM)\n"
      "  --tls-cert FILE   client certificate (PEM) for mutual TLS, with --tls-key\n"
      "  --tls-key FILE    its private key (PEM)\n"
      "  --tls-server-name NAME  the name in the server's certificate, when it is not\n"
      "                    the address's host\n"
      "  --timeout S       deadline of each call in seconds (default 30; 3600 for long operations)\n"
      "  --help            help (skeletonlab COMMAND --help for a command)\n"
      "  --version         the client's version\n"
      "\nexit status: 0 success, 1 the server refused (code and message on stderr) or could\n"
      "not be reached, 2 usage error (bad command line, recipe or local file), 130 cancelled\n"
      "by Ctrl-C.\n";
  return out;
}

}  // namespace skeletonlab::cli
