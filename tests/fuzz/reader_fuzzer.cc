// A libFuzzer target for one file reader, chosen at compile time by
// SKELETONLAB_FUZZ_READER (tests/fuzz/CMakeLists.txt builds one binary per
// reader from this file). Beyond "no crash, no leak, no undefined behaviour"
// (AddressSanitizer and UndefinedBehaviorSanitizer are on), each input checks
// the readers' contract:
//   - a refusal is INVALID_ARGUMENT (never INTERNAL, never another code);
//   - a skeleton that was read is valid (Validate), its report counts match,
//     and it survives the lossless formats exactly: native JSON keeps
//     everything, .skel keeps ids, positions, radii, flags and links;
//   - a mesh that was read has finite vertices, faces that index them, and at
//     least one face.
// A broken contract aborts, so libFuzzer keeps the input as a crash artifact.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "skeletonlab/graph/validate.h"
#include "skeletonlab/io/skeleton_io.h"
#include "skeletonlab/mesh/mesh_io.h"

namespace {

using namespace skeletonlab;

enum class Reader {
  kSkel,
  kCg,
  kCgr,
  kCskel,
  kPolylines,
  kSwc,
  kObj,
  kJson,
  kSkeletonAuto,
  kMeshOff,
  kMeshObj,
  kMeshPly,
  kMeshStl,
  kMeshAuto,
};

constexpr Reader kReader = static_cast<Reader>(SKELETONLAB_FUZZ_READER);

[[noreturn]] void Fail(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "reader contract broken: %s %s\n", what, detail.c_str());
  std::abort();
}

// A reader refuses with INVALID_ARGUMENT, or with RESOURCE_EXHAUSTED
// (IDS_EXHAUSTED) for ids that leave no room for new nodes.
void CheckRefusal(const Status& st) {
  if (st.code() == StatusCode::kResourceExhausted && st.reason() == "IDS_EXHAUSTED") return;
  if (st.code() != StatusCode::kInvalidArgument)
    Fail("refusal is not INVALID_ARGUMENT:", st.ToString());
}

// Same ids, nodes (bit for bit), links; and the same next id when `next_id`.
void CheckSame(const Skeleton& a, const Skeleton& b, bool next_id, const char* format) {
  if (a.SortedIds() != b.SortedIds()) Fail("round trip changed the ids through", format);
  for (NodeId id : a.SortedIds())
    if (!(*a.Find(id) == *b.Find(id))) Fail("round trip changed a node through", format);
  if (a.SortedLinks() != b.SortedLinks()) Fail("round trip changed the links through", format);
  if (next_id && a.next_id() != b.next_id()) Fail("round trip changed the next id through", format);
}

void CheckSkeleton(const ImportResult& r) {
  const Skeleton& s = r.skeleton;
  Status valid = Validate(s);
  if (!valid.ok()) Fail("an imported skeleton is invalid:", valid.ToString());
  if (r.report.nodes != s.NodeCount() || r.report.links != s.LinkCount())
    Fail("the report's counts differ from the skeleton's");
  ImportOptions json;
  json.format = SkeletonFormat::kNativeJson;
  StatusOr<ImportResult> back = ReadSkeleton(WriteSkeleton(s, SkeletonFormat::kNativeJson), json);
  if (!back.ok()) Fail("native JSON does not read back:", back.status().ToString());
  CheckSame(s, back->skeleton, /*next_id=*/true, "native JSON");
  ImportOptions skel;
  skel.format = SkeletonFormat::kSkel;
  back = ReadSkeleton(WriteSkeleton(s, SkeletonFormat::kSkel), skel);
  if (s.NodeCount() == 0) {
    if (back.ok() && back->skeleton.NodeCount() != 0) Fail(".skel of an empty skeleton has nodes");
    return;
  }
  if (!back.ok()) Fail(".skel does not read back:", back.status().ToString());
  CheckSame(s, back->skeleton, /*next_id=*/false, ".skel");
}

void CheckMesh(const MeshImport& m) {
  if (m.mesh.faces.empty()) Fail("a mesh without faces was accepted");
  for (const Vec3& v : m.mesh.vertices)
    if (!std::isfinite(v.x()) || !std::isfinite(v.y()) || !std::isfinite(v.z()))
      Fail("a mesh with a non-finite vertex was accepted");
  for (const Face& f : m.mesh.faces)
    for (std::uint32_t i : f)
      if (i >= m.mesh.vertices.size()) Fail("a face indexes a vertex that does not exist");
  (void)ComputeMeshInfo(m.mesh);
}

void ReadAsSkeleton(std::string_view data, std::optional<SkeletonFormat> format) {
  ImportOptions options;
  options.format = format;
  StatusOr<ImportResult> r = ReadSkeleton(data, options);
  if (!r.ok()) {
    CheckRefusal(r.status());
    return;
  }
  CheckSkeleton(*r);
}

void ReadAsMesh(std::string_view data, MeshFormat format) {
  StatusOr<MeshImport> r = ParseMesh(data, format);
  if (!r.ok()) {
    CheckRefusal(r.status());
    return;
  }
  CheckMesh(*r);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  std::string_view data(reinterpret_cast<const char*>(bytes), size);
  switch (kReader) {
    case Reader::kSkel:
      ReadAsSkeleton(data, SkeletonFormat::kSkel);
      break;
    case Reader::kCg:
      ReadAsSkeleton(data, SkeletonFormat::kCg);
      break;
    case Reader::kCgr:
      ReadAsSkeleton(data, SkeletonFormat::kCgr);
      break;
    case Reader::kCskel:
      ReadAsSkeleton(data, SkeletonFormat::kCskel);
      break;
    case Reader::kPolylines:
      ReadAsSkeleton(data, SkeletonFormat::kPolylines);
      break;
    case Reader::kSwc:
      ReadAsSkeleton(data, SkeletonFormat::kSwc);
      break;
    case Reader::kObj:
      ReadAsSkeleton(data, SkeletonFormat::kObj);
      break;
    case Reader::kJson:
      ReadAsSkeleton(data, SkeletonFormat::kNativeJson);
      break;
    case Reader::kSkeletonAuto:
      ReadAsSkeleton(data, std::nullopt);
      break;
    case Reader::kMeshOff:
      ReadAsMesh(data, MeshFormat::kOff);
      break;
    case Reader::kMeshObj:
      ReadAsMesh(data, MeshFormat::kObj);
      break;
    case Reader::kMeshPly:
      ReadAsMesh(data, MeshFormat::kPly);
      break;
    case Reader::kMeshStl:
      ReadAsMesh(data, MeshFormat::kStl);
      break;
    case Reader::kMeshAuto:
      ReadAsMesh(data, MeshFormat::kAuto);
      break;
  }
  return 0;
}
