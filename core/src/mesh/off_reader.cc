// OFF: an optional header keyword ([ST][C][N]OFF), the counts "nv nf [ne]"
// (on the header line or the next), nv vertex lines "x y z [extra values]"
// and nf face lines "n i1 .. in [colour values]". '#' starts a comment.
#include <cmath>
#include <string>

#include "mesh/mesh_readers.h"

namespace skeletonlab::mesh_internal {
namespace {

// The next line that is not blank after removing comments.
bool NextContent(LineReader& lines, std::vector<std::string_view>* tokens) {
  std::string_view line;
  while (lines.Next(&line)) {
    *tokens = Tokens(StripComment(line));
    if (!tokens->empty()) return true;
  }
  return false;
}

}  // namespace

StatusOr<MeshImport> ParseOff(std::string_view data) {
  LineReader lines(data);
  std::vector<std::string_view> t;
  if (!NextContent(lines, &t))
    return Status::InvalidArgument("the OFF file is empty").WithReason("EMPTY");

  std::size_t first_count = 0;  // index in t of the counts
  std::string_view head = t[0];
  std::int64_t dummy;
  if (!ParseInt(head, &dummy)) {
    if (head.size() < 3 || head.substr(head.size() - 3) != "OFF")
      return Malformed(lines.line(), "expected the OFF header, found '" + std::string(head) + "'");
    std::string_view prefix = head.substr(0, head.size() - 3);
    if (prefix.find('4') != std::string_view::npos || prefix.find('n') != std::string_view::npos)
      return Status::InvalidArgument("line " + std::to_string(lines.line()) + ": " +
                                     std::string(head) + " (not 3D) is not supported")
          .WithReason("UNSUPPORTED")
          .WithLine(lines.line());
    for (char c : prefix)
      if (c != 'S' && c != 'T' && c != 'C' && c != 'N')
        return Malformed(lines.line(), "unknown OFF header '" + std::string(head) + "'");
    if (t.size() > 1 && t[1] == "BINARY")
      return Status::InvalidArgument("line " + std::to_string(lines.line()) +
                                     ": binary OFF is not supported")
          .WithReason("UNSUPPORTED")
          .WithLine(lines.line());
    if (t.size() == 1) {  // counts on their own line
      if (!NextContent(lines, &t)) return Truncated(lines.line(), "no counts");
      first_count = 0;
    } else {
      first_count = 1;
    }
  }
  if (t.size() < first_count + 2)
    return Malformed(lines.line(), "expected the counts 'vertices faces [edges]'");
  std::int64_t nv = 0, nf = 0;
  if (!ParseInt(t[first_count], &nv) || !ParseInt(t[first_count + 1], &nf) || nv < 0 || nf < 0)
    return Malformed(lines.line(), "the counts are not non-negative integers");
  // Every vertex line takes at least 6 bytes and every face line at least 4.
  if (static_cast<std::uint64_t>(nv) > lines.remaining() / 2 + 1 ||
      static_cast<std::uint64_t>(nf) > lines.remaining() / 2 + 1)
    return Truncated(lines.line(), "the counts (" + std::to_string(nv) + " vertices, " +
                                       std::to_string(nf) + " faces) exceed the data");

  MeshAssembler out(MeshFormat::kOff);
  out.Reserve(static_cast<std::size_t>(nv), static_cast<std::size_t>(nf));
  for (std::int64_t i = 0; i < nv; ++i) {
    if (!NextContent(lines, &t))
      return Truncated(lines.line(), std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    if (t.size() < 3) return Malformed(lines.line(), "a vertex needs three coordinates");
    double x, y, z;
    if (!ParseDouble(t[0], &x) || !ParseDouble(t[1], &y) || !ParseDouble(t[2], &z))
      return Malformed(lines.line(), "a vertex coordinate is not a number");
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return NonFinite(lines.line());
    out.AddVertex(Vec3(x, y, z));
  }
  std::vector<std::uint32_t> corners;
  for (std::int64_t i = 0; i < nf; ++i) {
    if (!NextContent(lines, &t))
      return Truncated(lines.line(), std::to_string(i) + " of " + std::to_string(nf) + " faces");
    std::int64_t n = 0;
    if (!ParseInt(t[0], &n) || n < 0)
      return Malformed(lines.line(), "a face must start with its corner count");
    if (static_cast<std::size_t>(n) + 1 > t.size())
      return Malformed(lines.line(), "the face announces " + std::to_string(n) +
                                         " corners but lists " + std::to_string(t.size() - 1));
    corners.clear();
    for (std::int64_t k = 1; k <= n; ++k) {
      std::int64_t index = 0;
      if (!ParseInt(t[static_cast<std::size_t>(k)], &index))
        return Malformed(lines.line(), "a face index is not an integer");
      if (index < 0 || static_cast<std::uint64_t>(index) >= out.vertex_count())
        return BadIndex(lines.line(), index, out.vertex_count());
      corners.push_back(static_cast<std::uint32_t>(index));
    }
    out.AddPolygon(corners);
  }
  return out.Finish();
}

}  // namespace skeletonlab::mesh_internal
