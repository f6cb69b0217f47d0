// What skeletonlab prints: the --json objects of the README's "Command line"
// built from the API's messages, human-readable tables, and error messages that
// say what to do next.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "client/cpp/client.h"
#include "skeletonlab/v1/catalog.h"
#include "nlohmann/json.hpp"

namespace skeletonlab::cli {

namespace v1 = ::skeletonlab::v1;
using Json = nlohmann::ordered_json;

// "2024-05-01T12:00:00.123Z".
std::string FormatTime(std::int64_t ms_since_epoch);

// Skeleton file formats by their names in the descriptor ("skel", "swc", ...;
// v1::FormatName and v1::FormatFromPath in skeletonlab/v1/catalog.h give the
// name of one and guess one from a file name).
v1::SkeletonFormat ParseFormat(const std::string& name);  // throws UsageError
const std::vector<std::string>& FormatNames();

// Pieces of the --json objects.
Json LinkJson(const v1::Link& l);  // [a, b]
// {"id", "x", "y", "z", "radius", "articulation", "type", "tags", "locked"}
Json NodeJson(const v1::Node& n);
// Adds "added", "removed", "changed" (node ids) and "added_links", "removed_links".
void AddDeltaJson(const v1::Delta& d, Json* out);
Json ReportJson(const v1::OpReport& r);
Json KindsJson(const v1::KindCounts& k);
Json DocumentJson(const v1::Document& d);  // the keys of `info`
// Document.types and .tags without zero counts, sorted by type and by tag.
std::vector<std::pair<std::uint32_t, std::uint64_t>> SortedTypeCounts(const v1::Document& d);
std::vector<std::pair<std::string, std::uint64_t>> SortedTagCounts(const v1::Document& d);
Json ImportJson(const v1::ImportDocumentResponse& r);
Json CheckJson(const v1::CheckReport& r);
Json MeshJson(const v1::Mesh& m);
Json CommentJson(const v1::Comment& c);
Json PresenceJson(const v1::Presence& p);
Json SelectionJson(const v1::Selection& s);
Json RevisionJson(const v1::Revision& r);
// One line of `watch --json`.
Json WatchEventJson(const v1::WatchEvent& e);
Json ErrorJson(const client::Error& e);

// Human-readable forms.
std::string DeltaSummary(const v1::Delta& d);  // "+2 nodes (12, 13), -1 node (4), ..."
// Whether the delta changes nothing.
bool DeltaEmpty(const v1::Delta& d);
std::string WatchEventLine(const v1::WatchEvent& e);
std::string IdList(const std::vector<std::uint64_t>& ids, std::size_t max = 20);
void PrintTable(std::ostream& out, const std::vector<std::string>& headers,
                const std::vector<std::vector<std::string>>& rows);
std::string FormatNumber(double v);
// "1 node", "3 nodes".
std::string Plural(std::size_t n, const char* one, const char* many);

// The refusal for stderr: "<CODE>: <message>", the offending nodes, reason,
// line and conflicts, and a line saying what to do. `address` is the server's.
std::string ErrorText(const client::Error& e, const std::string& address);

}  // namespace skeletonlab::cli
