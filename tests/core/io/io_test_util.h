// Helpers of the io tests: read expecting success (and a valid skeleton), or
// expecting INVALID_ARGUMENT at a given line with a given reason; annotated
// skeletons (types, tags, locks, header) for the round trips.
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/graph/validate.h"
#include "skeletonlab/io/report.h"
#include "skeletonlab/status.h"
#include "testing/test_util.h"

namespace skeletonlab::testing {

template <typename Reader>
ImportResult MustRead(Reader&& read, std::string_view text) {
  StatusOr<ImportResult> r = read(text);
  EXPECT_TRUE(r.ok()) << r.status().ToString() << "\n" << text;
  if (!r.ok()) return {};
  EXPECT_OK(Validate(r->skeleton));
  EXPECT_EQ(r->report.nodes, r->skeleton.NodeCount());
  EXPECT_EQ(r->report.links, r->skeleton.LinkCount());
  return std::move(r).value();
}

template <typename Reader>
void ExpectInvalidAt(Reader&& read, std::string_view text, std::int64_t line,
                     std::string_view reason) {
  StatusOr<ImportResult> r = read(text);
  ASSERT_FALSE(r.ok()) << "accepted:\n" << text;
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << r.status().ToString();
  EXPECT_EQ(r.status().line(), line) << r.status().ToString() << "\n" << text;
  EXPECT_EQ(r.status().reason(), reason) << r.status().ToString() << "\n" << text;
  // The message names the line too.
  EXPECT_NE(r.status().message().find("line " + std::to_string(line)), std::string::npos)
      << r.status().message();
}

// RESOURCE_EXHAUSTED (IDS_EXHAUSTED) at `line`: ids that leave no room below
// kNodeIdLimit.
template <typename Reader>
void ExpectIdsExhaustedAt(Reader&& read, std::string_view text, std::int64_t line) {
  StatusOr<ImportResult> r = read(text);
  ASSERT_FALSE(r.ok()) << "accepted:\n" << text;
  EXPECT_EQ(r.status().code(), StatusCode::kResourceExhausted) << r.status().ToString();
  EXPECT_EQ(r.status().reason(), "IDS_EXHAUSTED") << r.status().ToString();
  EXPECT_EQ(r.status().line(), line) << r.status().ToString() << "\n" << text;
  EXPECT_NE(r.status().message().find("line " + std::to_string(line)), std::string::npos)
      << r.status().message();
}

// `s` with annotations on some of its nodes, chosen by id order: the first
// node a soma (type 1) and locked, every third one type 3, a custom type 42 on
// the last, tags with spaces and non-ASCII text on some, and a header of
// several lines (an empty one and leading spaces among them).
inline Skeleton Annotated(Skeleton s) {
  std::vector<NodeId> ids = s.SortedIds();
  for (std::size_t k = 0; k < ids.size(); ++k) {
    Node n = s.Get(ids[k]);
    if (k == 0) {
      n.type = kSomaType;
      n.locked = true;
      n.tags = TagSet{"soma", "to check"};
    } else if (k % 3 == 0) {
      n.type = 3;
    }
    if (k == ids.size() - 1 && k > 0) {
      n.type = 42;
      n.tags = TagSet{"ends", "caf\xC3\xA9 100%", "\xE2\x9C\x93 done", "a\"quote\\"};
      n.locked = true;
    }
    if (k % 4 == 2) n.tags.insert("uncertain");
    s.SetNode(n);
  }
  s.set_header(" Copyright (c) 2015 Someone\n\n  indented: caf\xC3\xA9 #2\n\ttab");
  return s;
}

// Whether some node of `s` has a type other than 0 (`types`), tags or a lock.
inline bool HasAnnotations(const Skeleton& s, bool types = true) {
  bool any = false;
  s.ForEachNode([&](const Node& n) {
    any = any || (types && n.type != kUndefinedType) || !n.tags.empty() || n.locked;
  });
  return any;
}

// The count of every item of `report.lost`, by its `what`.
inline std::map<std::string, std::size_t> LostCounts(const ExportReport& report) {
  std::map<std::string, std::size_t> out;
  for (const ExportReport::Loss& l : report.lost) out[l.what] = l.count;
  return out;
}

// Node by node, the annotations of `a` and `b` (same ids) are equal.
inline void ExpectSameAnnotations(const Skeleton& a, const Skeleton& b, std::string_view name) {
  a.ForEachNode([&](const Node& n) {
    const Node* m = b.Find(n.id);
    ASSERT_NE(m, nullptr) << name << ": node " << Value(n.id);
    EXPECT_EQ(m->type, n.type) << name << ": node " << Value(n.id);
    EXPECT_EQ(m->locked, n.locked) << name << ": node " << Value(n.id);
    EXPECT_EQ(m->tags.Join("|"), n.tags.Join("|")) << name << ": node " << Value(n.id);
  });
}

}  // namespace skeletonlab::testing
