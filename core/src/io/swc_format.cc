#include "skeletonlab/io/swc_format.h"

#include <algorithm>
#include <limits>
#include <unordered_map>
#include <vector>

#include "internal/dense_id_index.h"
#include "io/assembler.h"
#include "io/export_util.h"
#include "io/header_text.h"
#include "io/text_scan.h"

namespace skeletonlab {
namespace {

// The two comment lines the writer puts after the header, without their '#'.
// The reader leaves them out of the header, so that a write and a read give
// back the header that was written.
constexpr std::string_view kWriterMarkPrefix = " SWC written by SkeletonLab: ";
constexpr std::string_view kWriterMarkSuffix = " samples";
constexpr std::string_view kColumnsLine = " id type x y z radius parent";

bool IsWriterMark(std::string_view comment) {
  if (comment.size() <= kWriterMarkPrefix.size() + kWriterMarkSuffix.size() ||
      comment.substr(0, kWriterMarkPrefix.size()) != kWriterMarkPrefix ||
      comment.substr(comment.size() - kWriterMarkSuffix.size()) != kWriterMarkSuffix)
    return false;
  std::string_view count =
      comment.substr(kWriterMarkPrefix.size(),
                     comment.size() - kWriterMarkPrefix.size() - kWriterMarkSuffix.size());
  return std::all_of(count.begin(), count.end(), [](char c) { return c >= '0' && c <= '9'; });
}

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

// Sample id -> the index of its first sample.
using FirstSamples = internal::DenseIdIndex<>;

}  // namespace

StatusOr<ImportResult> ReadSwc(std::string_view content) {
  using namespace io_internal;
  SKL_RETURN_IF_ERROR(CheckNotEmpty(content, "SWC"));
  content = StripUtf8Bom(content);
  RepairLog log;
  SkeletonAssembler assembler(&log);

  // Pass 1: every sample, in file order, and the header: the comment lines
  // before the first sample.
  std::vector<Sample> samples;
  samples.reserve(CappedReserve(content.size() / 40, content.size(), 1));
  HeaderBuilder header(&log);
  bool in_header = true;
  bool after_mark = false;  // the previous header line was the writer's mark
  LineReader lines(content);
  std::string_view text;
  std::uint64_t max_id = 0;
  while (lines.Next(&text)) {
    std::size_t hash = text.find('#');
    if (hash != std::string_view::npos) {
      std::string_view comment = WithoutCarriageReturn(text.substr(hash + 1));
      text = text.substr(0, hash);
      if (in_header && Trim(text).empty()) {
        const bool mark = IsWriterMark(comment);
        if (!mark && !(after_mark && comment == kColumnsLine))
          header.AddLine(comment, lines.line_number());
        after_mark = mark;
        continue;
      }
      log.Add(repair_kind::kCommentsDropped,
              "comments after the first sample, not kept (the header keeps the comment lines "
              "before it)",
              lines.line_number());
    }
    if (Trim(text).empty()) continue;
    in_header = false;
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
  FirstSamples first(max_id, samples.size());  // id -> its first sample
  std::vector<std::size_t> repeats;
  auto make_node = [&](std::uint64_t id, const Sample& s) {
    Node node;
    node.id = NodeId{id};
    node.position = s.position;
    node.radius = s.radius;
    if (s.type >= 0 && s.type <= std::numeric_limits<std::uint32_t>::max()) {
      node.type = static_cast<std::uint32_t>(s.type);
    } else {
      log.Add(repair_kind::kTypesCleared,
              "sample types below 0 or above 4294967295, set to 0 (undefined)", s.line, NodeId{id});
    }
    return node;
  };
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    if (!first.Insert(s.id, static_cast<std::uint32_t>(i))) {
      repeats.push_back(i);
      continue;
    }
    SKL_RETURN_IF_ERROR(assembler.AddNode(make_node(s.id, s), s.line));
  }

  // Repeated ids: identical repeats are dropped, differing ones get new ids
  // above every id of the file.
  std::vector<std::pair<std::uint64_t, std::size_t>> kept_repeats;  // new id, sample index
  std::uint64_t fresh = max_id + 1;
  for (std::size_t i : repeats) {
    const Sample& s = samples[i];
    const Sample& f = samples[first.Find(s.id)];
    bool identical = f.type == s.type && f.position == s.position && f.radius == s.radius &&
                     f.parent == s.parent;
    const char* message =
        "repeated sample ids: exact repeats dropped, differing samples kept under new ids";
    if (identical) {
      log.Add(repair_kind::kRepeatedIds, message, s.line, NodeId{s.id});
      continue;
    }
    SKL_RETURN_IF_ERROR(assembler.AddNode(make_node(fresh, s), s.line));
    log.Add(repair_kind::kRepeatedIds, message, s.line, NodeId{fresh});
    kept_repeats.emplace_back(fresh, i);
    ++fresh;
  }

  // Pass 3: links to parents, roots, order.
  std::size_t roots = 0;
  auto link_to_parent = [&](std::uint64_t child, std::size_t index) {
    const Sample& s = samples[index];
    const std::uint32_t parent =
        s.parent >= 0 ? first.Find(static_cast<std::uint64_t>(s.parent)) : FirstSamples::kNone;
    if (parent == FirstSamples::kNone || s.parent == static_cast<std::int64_t>(child)) {
      ++roots;  // a root, a sample whose parent does not exist, or its own parent
      log.Add(repair_kind::kSeveralRoots, "several roots (each starts a tree)", 0, NodeId{child},
              0);
    } else if (parent > index) {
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
  SKL_ASSIGN_OR_RETURN(ImportResult result, assembler.Finish(SkeletonFormat::kSwc, options));
  result.skeleton.set_header(header.Take());
  return result;
}

std::string WriteSwc(const Skeleton& skeleton, ExportReport* report) {
  using namespace io_internal;
  std::string out;
  out.reserve(64 + skeleton.header().size() + skeleton.NodeCount() * 128);
  ForEachHeaderLine(skeleton.header(), [&](std::string_view line) {
    out += '#';
    out += line;
    out += '\n';
  });
  out += '#';
  out += kWriterMarkPrefix;
  AppendUint(&out, skeleton.NodeCount());
  out += kWriterMarkSuffix;
  out += "\n#";
  out += kColumnsLine;
  out += '\n';

  std::vector<NodeId> ids = skeleton.SortedIds();
  std::unordered_map<NodeId, std::uint64_t> parent;  // visited; value unused for roots
  parent.reserve(ids.size());
  std::vector<NodeId> queue;
  queue.reserve(ids.size());
  std::size_t tree_links = 0;
  auto emit = [&](NodeId id, std::int64_t parent_id) {
    const Node& n = skeleton.Get(id);
    AppendUint(&out, Value(id));
    out += ' ';
    AppendUint(&out, n.type);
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
    AddLostTags(skeleton, report);
    AddLostLocks(skeleton, report);
    AddLostNextId(skeleton, ids, report);
  }
  return out;
}

}  // namespace skeletonlab
