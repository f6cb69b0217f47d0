// Helpers of the io tests: read expecting success (and a valid skeleton), or
// expecting INVALID_ARGUMENT at a given line with a given reason.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <string_view>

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

}  // namespace skeletonlab::testing
