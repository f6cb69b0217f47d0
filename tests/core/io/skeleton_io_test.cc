#include "skeletonlab/io/skeleton_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <random>
#include <string>

#include "core/io/io_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/io/file.h"
#include "testing/real_skeletons.h"
#include "testing/test_skeletons.h"

namespace skeletonlab {
namespace {

namespace fs = std::filesystem;

std::string TempPath(std::string_view name) {
  return (fs::temp_directory_path() /
          ("skeletonlab_io_test_" + std::to_string(::getpid()) + "_" + std::string(name)))
      .string();
}

TEST(FormatTest, NamesAndExtensions) {
  for (SkeletonFormat f : kAllSkeletonFormats) {
    EXPECT_EQ(FormatFromName(FormatName(f)), f);
    EXPECT_EQ(FormatFromName(FormatExtension(f)), f);
    EXPECT_EQ(FormatFromFileName("dir.x/model" + std::string(FormatExtension(f))), f);
  }
  EXPECT_EQ(FormatFromFileName("A/B/CACTUS.SKEL"), SkeletonFormat::kSkel);
  EXPECT_EQ(FormatFromFileName("skel-poly.cgal"), SkeletonFormat::kPolylines);
  EXPECT_EQ(FormatFromFileName("skel.polylines"), SkeletonFormat::kPolylines);
  EXPECT_EQ(FormatFromFileName("notes.txt"), std::nullopt);
  EXPECT_EQ(FormatFromFileName("skel"), std::nullopt);
  EXPECT_EQ(FormatFromFileName(".skel/file"), std::nullopt);
  EXPECT_EQ(FormatFromName("nonsense"), std::nullopt);
  EXPECT_TRUE(FormatIsLossless(SkeletonFormat::kSkel));
  EXPECT_TRUE(FormatIsLossless(SkeletonFormat::kNativeJson));
  EXPECT_FALSE(FormatIsLossless(SkeletonFormat::kSwc));
}

TEST(SniffFormatTest, RecognisesEveryFormatsOwnOutput) {
  for (const auto& [name, s] : testing::AllTestSkeletons()) {
    if (s.NodeCount() < 2) continue;
    for (SkeletonFormat f : kAllSkeletonFormats) {
      std::optional<SkeletonFormat> sniffed = SniffFormat(WriteSkeleton(s, f));
      SkeletonFormat expected = f == SkeletonFormat::kCgr ? SkeletonFormat::kCg : f;
      EXPECT_EQ(sniffed, expected) << name << " as " << FormatName(f);
    }
  }
}

TEST(SniffFormatTest, RealFilesAndAmbiguousContent) {
  for (auto [file, format] : {std::pair{"cactus.skel", SkeletonFormat::kSkel},
                              std::pair{"dino.skel", SkeletonFormat::kSkel},
                              std::pair{"neuron.swc", SkeletonFormat::kSwc}}) {
    StatusOr<std::string> text =
        ReadTextFile(testing::TestDataPath(std::string("skeletons/") + file));
    ASSERT_OK(text);
    EXPECT_EQ(SniffFormat(*text), format) << file;
  }
  EXPECT_EQ(SniffFormat("# header\n1 1 0 0 0 2 -1  # soma\n2 3 1 0 0 0.5 1 # axon\n"),
            SkeletonFormat::kSwc);
  EXPECT_EQ(SniffFormat("hello world\n"), std::nullopt);
  EXPECT_EQ(SniffFormat("\x01\x02\x03"), std::nullopt);
  EXPECT_EQ(SniffFormat("1 2 3\n4 5 6\n"), std::nullopt);
  // Found by fuzzing: a huge count of points overflowed `3n + 1`.
  EXPECT_EQ(SniffFormat("9223372036854775807 1 2 3\n"), std::nullopt);
  EXPECT_EQ(SniffFormat("6148914691236517206 1 2 3\n"), std::nullopt);
  EXPECT_EQ(SniffFormat("  {\"format\":\"skeletonlab\"}"), SkeletonFormat::kNativeJson);
}

TEST(DetectFormatTest, NameDecidesUnlessContentClearlyDisagrees) {
  std::string skel = WriteSkeleton(testing::MakeChain(3), SkeletonFormat::kSkel);
  EXPECT_EQ(*DetectFormat(skel, "a.skel"), SkeletonFormat::kSkel);
  EXPECT_EQ(*DetectFormat(skel, ""), SkeletonFormat::kSkel);
  EXPECT_EQ(*DetectFormat(skel, "a.json"), SkeletonFormat::kSkel);  // content wins
  std::string cg = WriteSkeleton(testing::MakeChain(3), SkeletonFormat::kCg);
  EXPECT_EQ(*DetectFormat(cg, "a.cgr"), SkeletonFormat::kCgr);           // same family: the name
  EXPECT_EQ(*DetectFormat("garbage\n", "a.swc"), SkeletonFormat::kSwc);  // the reader refuses it
  StatusOr<SkeletonFormat> unknown = DetectFormat("garbage\n", "a.txt");
  EXPECT_CODE(unknown, kInvalidArgument);
  EXPECT_EQ(unknown.status().reason(), "UNKNOWN_FORMAT");
  EXPECT_EQ(unknown.status().line(), 1);
  EXPECT_EQ(DetectFormat(" \n", "a.skel").status().reason(), "EMPTY_FILE");
}

TEST(ReadSkeletonTest, ReportsFormatFromContent) {
  std::string skel = WriteSkeleton(testing::MakeChain(3), SkeletonFormat::kSkel);
  StatusOr<ImportResult> r = ReadSkeleton(skel, {}, "misnamed.json");
  ASSERT_OK(r);
  EXPECT_EQ(r->report.format, SkeletonFormat::kSkel);
  EXPECT_EQ(r->report.Count(repair_kind::kFormatFromContent), 1u);
  // An explicit format is obeyed (and this content is not SWC).
  ImportOptions swc;
  swc.format = SkeletonFormat::kSwc;
  EXPECT_CODE(ReadSkeleton(skel, swc), kInvalidArgument);
}

TEST(ReadSkeletonTest, RefusesBadWeldTolerance) {
  ImportOptions o;
  o.weld_tolerance = -1;
  StatusOr<ImportResult> r = ReadSkeleton("1 0 0 0\n", o, "a.polylines.txt");
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "BAD_OPTION");
}

TEST(ReadSkeletonTest, WeldToleranceReachesPolylinesAndObj) {
  ImportOptions o;
  o.weld_tolerance = 0.5;
  StatusOr<ImportResult> p = ReadSkeleton("2 0 0 0 1 0 0\n2 1.25 0 0 2 0 0\n", o, "a.cgal");
  ASSERT_OK(p);
  EXPECT_EQ(p->skeleton.NodeCount(), 3u);
  StatusOr<ImportResult> obj =
      ReadSkeleton("v 0 0 0\nv 0.25 0 0\nv 1 0 0\nl 1 3\nl 2 3\n", o, "a.obj");
  ASSERT_OK(obj);
  EXPECT_EQ(obj->skeleton.NodeCount(), 2u);
  EXPECT_EQ(obj->report.Count(repair_kind::kDuplicateLinks), 1u);
}

// Regression (docs/architecture.md, "The original tool's defects"): a missing
// or empty file crashed the original tool.
TEST(ReadSkeletonFileTest, RegressionMissingAndEmptyFiles) {
  StatusOr<ImportResult> missing = ReadSkeletonFile(TempPath("does_not_exist.skel"));
  EXPECT_CODE(missing, kNotFound);
  std::string empty = TempPath("empty.skel");
  ASSERT_OK(WriteTextFile(empty, ""));
  StatusOr<ImportResult> r = ReadSkeletonFile(empty);
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "EMPTY_FILE");
  EXPECT_EQ(r.status().line(), 1);
  for (SkeletonFormat f : kAllSkeletonFormats) {
    ImportOptions o;
    o.format = f;
    StatusOr<ImportResult> each = ReadSkeletonFile(empty, o);
    EXPECT_CODE(each, kInvalidArgument);
    EXPECT_EQ(each.status().reason(), "EMPTY_FILE") << FormatName(f);
  }
  EXPECT_CODE(ReadSkeletonFile(fs::temp_directory_path().string()), kInvalidArgument);
  fs::remove(empty);
}

TEST(WriteSkeletonFileTest, WritesByExtensionAndReadsBack) {
  Skeleton s = testing::MakeHuman();
  for (SkeletonFormat f : kAllSkeletonFormats) {
    std::string path = TempPath("human" + std::string(FormatExtension(f)));
    ExportReport report;
    ASSERT_OK(WriteSkeletonFile(s, path, std::nullopt, &report));
    EXPECT_EQ(report.format, f);
    StatusOr<ImportResult> back = ReadSkeletonFile(path);
    ASSERT_OK(back);
    EXPECT_EQ(back->report.format, f);
    EXPECT_EQ(back->skeleton.NodeCount(), s.NodeCount());
    if (FormatIsLossless(f)) {
      EXPECT_EQ(back->skeleton, s) << FormatName(f);
      EXPECT_TRUE(report.lost.empty());
    } else {
      EXPECT_FALSE(report.lost.empty()) << FormatName(f);  // radii or flags at least
    }
    fs::remove(path);
  }
  EXPECT_CODE(WriteSkeletonFile(s, TempPath("human.txt")), kInvalidArgument);
  EXPECT_CODE(WriteSkeletonFile(s, TempPath("no_such_dir") + "/x.skel"), kNotFound);
}

TEST(WriteSkeletonTest, OtherFormatsReportLostComments) {
  DocumentExtras extras;
  extras.name = "doc";
  extras.comments.push_back(DocumentComment{});
  ExportReport report;
  WriteSkeleton(testing::MakeChain(2), SkeletonFormat::kSkel, &report, &extras);
  EXPECT_TRUE(report.Lost("comments"));
  EXPECT_TRUE(report.Lost("name"));
  WriteSkeleton(testing::MakeChain(2), SkeletonFormat::kNativeJson, &report, &extras);
  EXPECT_TRUE(report.lost.empty());
}

TEST(WriteSkeletonTest, EveryFormatKeepsOrReportsTypesTagsLocksAndTheHeader) {
  const Skeleton s = testing::Annotated(testing::MakeHuman());
  const std::size_t typed = 7, tagged = 6, locked = 2, header_lines = 4;
  for (SkeletonFormat f : kAllSkeletonFormats) {
    const bool lossless = FormatIsLossless(f);
    const bool swc = f == SkeletonFormat::kSwc;
    ExportReport report;
    std::string text = WriteSkeleton(s, f, &report);
    EXPECT_EQ(report.Lost("types"), !lossless && !swc) << FormatName(f);
    EXPECT_EQ(report.Lost("tags"), !lossless) << FormatName(f);
    EXPECT_EQ(report.Lost("locks"), !lossless) << FormatName(f);
    EXPECT_EQ(report.Lost("header"), !lossless && !swc) << FormatName(f);
    std::map<std::string, std::size_t> counts = testing::LostCounts(report);
    if (!lossless && !swc) {
      EXPECT_EQ(counts["types"], typed) << report.Summary();
      EXPECT_EQ(counts["header"], header_lines) << report.Summary();
    }
    if (!lossless) {
      EXPECT_EQ(counts["tags"], tagged) << report.Summary();
      EXPECT_EQ(counts["locks"], locked) << report.Summary();
    }
    ImportOptions o;
    o.format = f;
    StatusOr<ImportResult> back = ReadSkeleton(text, o);
    ASSERT_OK(back);
    if (lossless) {
      EXPECT_EQ(back->skeleton, s) << FormatName(f) << Skeleton::Describe(s, back->skeleton);
      EXPECT_EQ(back->skeleton.header(), s.header()) << FormatName(f);
    } else if (swc) {
      EXPECT_EQ(back->skeleton.header(), s.header());
    } else {
      EXPECT_EQ(back->skeleton.header(), "") << FormatName(f);
    }

    // Without annotations nothing of them is reported.
    ExportReport plain;
    WriteSkeleton(testing::MakeHuman(), f, &plain);
    for (const char* what : {"types", "tags", "locks", "header"})
      EXPECT_FALSE(plain.Lost(what)) << FormatName(f) << ": " << what;
  }
}

// Every hand-made quirk file reads through detection (name and content), gives
// a valid skeleton, and its report is not empty.
TEST(QuirkFilesTest, EveryQuirkFileReadsWithDetection) {
  std::size_t files = 0;
  for (const fs::directory_entry& e :
       fs::directory_iterator(testing::TestDataPath("skeletons/quirks"))) {
    const std::string path = e.path().string();
    StatusOr<ImportResult> r = ReadSkeletonFile(path);
    ASSERT_TRUE(r.ok()) << path << ": " << r.status().ToString();
    EXPECT_OK(Validate(r->skeleton));
    EXPECT_EQ(std::optional(r->report.format), FormatFromFileName(path)) << path;
    EXPECT_FALSE(r->report.repairs.empty()) << path;
    EXPECT_EQ(r->report.Find(repair_kind::kFormatFromContent), nullptr) << path;
    // Content alone finds the same family.
    StatusOr<std::string> text = ReadTextFile(path);
    ASSERT_OK(text);
    std::optional<SkeletonFormat> sniffed = SniffFormat(*text);
    ASSERT_TRUE(sniffed.has_value()) << path;
    SkeletonFormat expected =
        r->report.format == SkeletonFormat::kCgr ? SkeletonFormat::kCg : r->report.format;
    EXPECT_EQ(*sniffed, expected) << path;
    ++files;
  }
  EXPECT_GE(files, 20u);
}

// Whatever the bytes, a reader returns a valid skeleton or INVALID_ARGUMENT
// with a line inside the text; it never crashes or hangs.
TEST(RobustnessTest, RandomMutationsOfEveryFormatNeverCrash) {
  std::mt19937 rng(12345);
  const Skeleton base = testing::MakeHuman();
  const std::string alphabet = "0123456789 -+.eE\n\t#{}[],:\"vlnaif\x01\xff";
  std::size_t accepted = 0, refused = 0;
  for (SkeletonFormat f : kAllSkeletonFormats) {
    const std::string original = WriteSkeleton(base, f);
    ImportOptions o;
    o.format = f;
    for (int trial = 0; trial < 400; ++trial) {
      std::string text = original;
      std::uniform_int_distribution<int> edits(1, 6);
      for (int k = edits(rng); k > 0; --k) {
        std::uniform_int_distribution<std::size_t> pos(0, text.empty() ? 0 : text.size() - 1);
        std::uniform_int_distribution<std::size_t> ch(0, alphabet.size() - 1);
        switch (rng() % 4) {
          case 0:
            if (!text.empty()) text[pos(rng)] = alphabet[ch(rng)];
            break;
          case 1:
            text.insert(pos(rng), 1, alphabet[ch(rng)]);
            break;
          case 2:
            if (!text.empty()) text.erase(pos(rng), 1 + rng() % 8);
            break;
          case 3:
            text.resize(pos(rng));
            break;  // truncation
        }
      }
      StatusOr<ImportResult> r = ReadSkeleton(text, o);
      if (r.ok()) {
        ++accepted;
        EXPECT_OK(Validate(r->skeleton));
      } else {
        ++refused;
        ASSERT_EQ(r.status().code(), StatusCode::kInvalidArgument)
            << FormatName(f) << ": " << r.status().ToString();
        std::int64_t lines = 1 + std::count(text.begin(), text.end(), '\n');
        EXPECT_GE(r.status().line(), 1) << r.status().ToString();
        EXPECT_LE(r.status().line(), lines) << r.status().ToString();
      }
    }
  }
  EXPECT_GT(accepted, 0u);
  EXPECT_GT(refused, 0u);
}

TEST(RobustnessTest, RandomBytesAreRefusedOrRead) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 300; ++trial) {
    std::string text(1 + rng() % 200, '\0');
    for (char& c : text) c = static_cast<char>(rng() % 256);
    for (SkeletonFormat f : kAllSkeletonFormats) {
      ImportOptions o;
      o.format = f;
      StatusOr<ImportResult> r = ReadSkeleton(text, o);
      if (r.ok()) {
        EXPECT_OK(Validate(r->skeleton));
      } else {
        EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << r.status().ToString();
      }
    }
    StatusOr<ImportResult> detected = ReadSkeleton(text);
    if (!detected.ok()) EXPECT_CODE(detected, kInvalidArgument);
  }
}

}  // namespace
}  // namespace skeletonlab

namespace skeletonlab {
namespace {

TEST(ReadSkeletonTest, AcceptsAUtf8ByteOrderMark) {
  const std::string bom = "\xEF\xBB\xBF";
  for (SkeletonFormat f : kAllSkeletonFormats) {
    std::string text = bom + WriteSkeleton(testing::MakeChain(3), f);
    StatusOr<ImportResult> r = ReadSkeleton(text);
    ASSERT_TRUE(r.ok()) << FormatName(f) << ": " << r.status().ToString();
    EXPECT_EQ(r->skeleton.NodeCount(), 3u) << FormatName(f);
    EXPECT_EQ(r->report.format == SkeletonFormat::kCgr ? SkeletonFormat::kCg : r->report.format,
              f == SkeletonFormat::kCgr ? SkeletonFormat::kCg : f);
  }
  StatusOr<ImportResult> only = ReadSkeleton(bom + "\n", {}, "a.skel");
  EXPECT_EQ(only.status().reason(), "EMPTY_FILE");
}

TEST(ReportTest, SummariesNameCountsKindsAndLines) {
  StatusOr<ImportResult> r = ReadSkeleton(
      "D Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n3\n0 0 0 0 1 1 1\n1 1 0 0 1 1 0\n"
      "2 5 5 5 1 0\n",
      {}, "x.skel");
  ASSERT_OK(r);
  std::string summary = r->report.Summary();
  EXPECT_NE(summary.find("skel: 3 nodes, 1 link, 2 components"), std::string::npos) << summary;
  EXPECT_NE(summary.find("HEADER_REPAIRED x1"), std::string::npos) << summary;
  EXPECT_NE(summary.find("line 1"), std::string::npos) << summary;
  EXPECT_NE(summary.find("ISOLATED_NODES x1"), std::string::npos) << summary;
  EXPECT_EQ(r->report.Find(repair_kind::kIsolatedNodes)->nodes, std::vector<NodeId>{NodeId{2}});
  EXPECT_EQ(r->report.Count("NO_SUCH_KIND"), 0u);

  ExportReport lossless;
  WriteSkeleton(testing::MakeHuman(), SkeletonFormat::kNativeJson, &lossless);
  EXPECT_EQ(lossless.Summary(), "json: wrote 17 nodes, 16 links; nothing lost");
  ExportReport lossy;
  WriteSkeleton(testing::MakeHuman(), SkeletonFormat::kCg, &lossy);
  EXPECT_TRUE(lossy.Lost("radii"));
  EXPECT_TRUE(lossy.Lost("articulation flags"));
  EXPECT_FALSE(lossy.Lost("node ids"));  // 0..16 already
  EXPECT_NE(lossy.Summary().find("4 were not written"), std::string::npos) << lossy.Summary();
}

TEST(ReportTest, ExamplesAreTheSmallestLinesAndNodes) {
  // 20 isolated nodes listed in decreasing id order: the examples are the 8
  // smallest ids, sorted.
  std::string text = "ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n20\n";
  for (int id = 19; id >= 0; --id) text += std::to_string(id) + " 0 0 0 1 0\n";
  StatusOr<ImportResult> r = ReadSkeleton(text, {}, "x.skel");
  ASSERT_OK(r);
  const Repair* iso = r->report.Find(repair_kind::kIsolatedNodes);
  ASSERT_NE(iso, nullptr);
  EXPECT_EQ(iso->count, 20u);
  ASSERT_EQ(iso->nodes.size(), Repair::kMaxExamples);
  for (std::size_t k = 0; k < iso->nodes.size(); ++k) EXPECT_EQ(iso->nodes[k], NodeId{k});
}

}  // namespace
}  // namespace skeletonlab

namespace skeletonlab {
namespace {

TEST(EmptySkeletonTest, WritesAndReadsBackWhereTheFormatCanSayEmpty) {
  Skeleton empty;
  empty.ReserveIdsBelow(NodeId{12});
  for (SkeletonFormat f : kAllSkeletonFormats) {
    ExportReport report;
    std::string text = WriteSkeleton(empty, f, &report);
    EXPECT_EQ(report.nodes, 0u);
    ImportOptions o;
    o.format = f;
    StatusOr<ImportResult> back = ReadSkeleton(text, o);
    if (f == SkeletonFormat::kPolylines) {
      EXPECT_TRUE(text.empty());
      EXPECT_TRUE(report.Lost("empty skeleton"));
      EXPECT_EQ(back.status().reason(), "EMPTY_FILE");
      continue;
    }
    ASSERT_TRUE(back.ok()) << FormatName(f) << ": " << back.status().ToString() << "\n" << text;
    EXPECT_TRUE(back->skeleton.empty()) << FormatName(f);
    EXPECT_EQ(back->report.Count(repair_kind::kEmpty), 1u) << FormatName(f);
    EXPECT_EQ(back->report.components, 0u);
    if (FormatIsLossless(f)) {
      EXPECT_EQ(back->skeleton.next_id(), NodeId{12}) << FormatName(f);
    } else {
      EXPECT_TRUE(report.Lost("next id")) << FormatName(f);
    }
  }
}

}  // namespace
}  // namespace skeletonlab
