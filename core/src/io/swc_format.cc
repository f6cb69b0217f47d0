#include "skeletonlab/io/swc_format.h"

#include <algorithm>
#include <unordered_map>
#include <vector>

#include "io/assembler.h"
#include "io/export_util.h"
#include "io/text_scan.h"

namespace skeletonlab {
namespace {

struct Sample {
  std::uint64_t id;
  std::int64_t type;
  Vec3 position;
  double radius;
  std::int64_t parent;  // < 0: root
  std::int64_t line;
};

Status ReadSample(std::string_view text, std::int64_t line, Sample* s, bool* extra) {
  using namespace io_internal;
  Tokens t(text);
  std::int64_t id;
  SKL_RETURN_IF_ERROR(ReadInt(t, line, "a sample id", &id));
  if (id < 0) return LineError(line, kParseError, "negative sample id " + std::to_string(id));
  s->id = static_cast<std::uint64_t>(id);
  SKL_RETURN_IF_ERROR(ReadInt(t, line, "a sample type", &s->type));
  SKL_RETURN_IF_ERROR(ReadFinite(t, line, "the x coordinate", &s->position.x()));
  SKL_RETURN_IF_ERROR(ReadFinite(t, line, "the y coordinate", &s->position.y()));
  SKL_RETURN_IF_ERROR(ReadFinite(t, line, "the z coordinate", &s->position.z()));
  SKL_RETURN_IF_ERROR(ReadRadius(t, line, &s->radius));
  SKL_RETURN_IF_ERROR(ReadInt(t, line, "a parent id", &s->parent));
  s->line = line;
  *extra = !t.AtEnd();
  return Status::Ok();
}

}  // namespace

StatusOr<ImportResult> ReadSwc(std::string_view content) {
  using namespace io_internal;
  SKL_RETURN_IF_ERROR(CheckNotEmpty(content, "SWC"));
  content = StripUtf8Bom(content);
  RepairLog log;
  SkeletonAssembler assembler(&log);

  // Pass 1: every sample, in file order.
  std::vector<Sample> samples;
  samples.reserve(CappedReserve(content.size() / 40, content.size(), 1));
  LineReader lines(content);
  std::string_view text;
  std::uint64_t max_id = 0;
  while (lines.Next(&text)) {
    std::size_t hash = text.find('#');
    if (hash != std::string_view::npos) text = text.substr(0, hash);
    if (Trim(text).empty()) continue;
    Sample s;
    bool extra = false;
    SKL_RETURN_IF_ERROR(ReadSample(text, lines.line_number(), &s, &extra));
    if (extra)
      log.Add(repair_kind::kExtraValues, "values after the seventh column, ignored", s.line,
              NodeId{s.id});
    max_id = std::max(max_id, s.id);
    samples.push_back(s);
  }

  // Pass 2: nodes. The first sample of an id wins; repeats are set aside.
  assembler.Reserve(samples.size(), samples.size());
  std::unordered_map<std::uint64_t, std::uint32_t> first;  // id -> its first sample
  first.reserve(samples.size());
  std::vector<std::size_t> repeats;
  std::size_t typed = 0;
  std::int64_t typed_line = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    if (s.type != 0 && typed++ == 0) typed_line = s.line;
    if (!first.emplace(s.id, static_cast<std::uint32_t>(i)).second) {
      repeats.push_back(i);
      continue;
    }
    Node node;
    node.id = NodeId{s.id};
    node.position = s.position;
    node.radius = s.radius;
    SKL_RETURN_IF_ERROR(assembler.AddNode(node, s.line));
  }
  if (typed > 0)
    log.Add(repair_kind::kIgnoredFields, "sample types (column 2) are not kept", typed_line,
            std::nullopt, typed);

  // Repeated ids: identical repeats are dropped, differing ones get new ids
  // above every id of the file.
  std::vector<std::pair<std::uint64_t, std::size_t>> kept_repeats;  // new id, sample index
  std::uint64_t fresh = max_id + 1;
  for (std::size_t i : repeats) {
    const Sample& s = samples[i];
    const Sample& f = samples[first.at(s.id)];
    bool identical = f.type == s.type && f.position == s.position && f.radius == s.radius &&
                     f.parent == s.parent;
    const char* message =
        "repeated sample ids: exact repeats dropped, differing samples kept under new ids";
    if (identical) {
      log.Add(repair_kind::kRepeatedIds, message, s.line, NodeId{s.id});
      continue;
    }
    Node node;
    node.id = NodeId{fresh};
    node.position = s.position;
    node.radius = s.radius;
    SKL_RETURN_IF_ERROR(assembler.AddNode(node, s.line));
    log.Add(repair_kind::kRepeatedIds, message, s.line, NodeId{fresh});
    kept_repeats.emplace_back(fresh, i);
    ++fresh;
  }

  // Pass 3: links to parents, roots, order.
  std::size_t roots = 0;
  auto link_to_parent = [&](std::uint64_t child, std::size_t index) {
    const Sample& s = samples[index];
    auto parent = s.parent >= 0 ? first.find(static_cast<std::uint64_t>(s.parent)) : first.end();
    if (parent == first.end() || s.parent == static_cast<std::int64_t>(child)) {
      ++roots;  // a root, a sample whose parent does not exist, or its own parent
      log.Add(repair_kind::kSeveralRoots, "several roots (each starts a tree)", 0, NodeId{child},
              0);
    } else if (parent->second > index) {
      log.Add(repair_kind::kUnorderedSamples, "samples listed before their parent, linked", s.line,
              NodeId{child});
    }
    if (s.parent >= 0) assembler.RequestLink(child, static_cast<std::uint64_t>(s.parent), s.line);
  };
  {
    std::size_t r = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (r < repeats.size() && repeats[r] == i) {
        ++r;
        continue;
      }
      link_to_parent(samples[i].id, i);
    }
  }
  for (auto [id, index] : kept_repeats) link_to_parent(id, index);
  if (roots > 1) {
    log.Add(repair_kind::kSeveralRoots, "several roots (each starts a tree)", 0, std::nullopt,
            roots);
  } else {
    log.Drop(repair_kind::kSeveralRoots);
  }

  SkeletonAssembler::Options options;
  options.missing_kind = repair_kind::kMissingParents;
  options.missing_message =
      "parents that are not samples of the file: links dropped, samples made roots";
  return assembler.Finish(SkeletonFormat::kSwc, options);
}

std::string WriteSwc(const Skeleton& skeleton, ExportReport* report) {
  using namespace io_internal;
  std::string out;
  out.reserve(64 + skeleton.NodeCount() * 128);
  out += "# SWC written by SkeletonLab: ";
  AppendUint(&out, skeleton.NodeCount());
  out += " samples\n# id type x y z radius parent\n";

  std::vector<NodeId> ids = skeleton.SortedIds();
  std::unordered_map<NodeId, std::uint64_t> parent;  // visited; value unused for roots
  parent.reserve(ids.size());
  std::vector<NodeId> queue;
  queue.reserve(ids.size());
  std::size_t tree_links = 0;
  auto emit = [&](NodeId id, std::int64_t parent_id) {
    const Node& n = skeleton.Get(id);
    AppendUint(&out, Value(id));
    out += " 0";
    for (double v : {n.position.x(), n.position.y(), n.position.z(), n.radius}) {
      out += ' ';
      AppendDouble(&out, v);
    }
    out += ' ';
    AppendInt(&out, parent_id);
    out += '\n';
  };
  for (NodeId root : ids) {
    if (parent.count(root)) continue;
    parent.emplace(root, 0);
    queue.clear();
    queue.push_back(root);
    emit(root, -1);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      NodeId cur = queue[q];
      std::span<const NodeId> nb = skeleton.Neighbors(cur);
      std::vector<NodeId> sorted(nb.begin(), nb.end());
      std::sort(sorted.begin(), sorted.end());
      for (NodeId m : sorted) {
        if (parent.count(m)) continue;
        parent.emplace(m, Value(cur));
        emit(m, static_cast<std::int64_t>(Value(cur)));
        ++tree_links;
        queue.push_back(m);
      }
    }
  }

  if (report != nullptr) {
    BeginReport(skeleton, SkeletonFormat::kSwc, tree_links, report);
    std::size_t loops = skeleton.LinkCount() - tree_links;
    if (loops > 0)
      report->lost.push_back({"links closing loops", loops,
                              "SWC is a forest: " + std::to_string(loops) +
                                  " links that close loops were not written"});
    AddLostArticulations(skeleton, report);
    AddLostNextId(skeleton, ids, report);
  }
  return out;
}

}  // namespace skeletonlab
