// Conversion of file formats, import and export reports, and comments between
// the core's io types and the API.
#pragma once

#include <string>

#include "skeletonlab/io/report.h"
#include "skeletonlab/io/skeleton_io.h"
#include "skeletonlab/v1/documents.pb.h"

namespace skeletonlab::server {

namespace v1 = ::skeletonlab::v1;

// INVALID_ARGUMENT for SKELETON_FORMAT_UNSPECIFIED or an unknown value.
StatusOr<SkeletonFormat> FormatFromProto(v1::SkeletonFormat f);
v1::SkeletonFormat FormatToProto(SkeletonFormat f);

void ToProto(const ImportReport& r, v1::ImportReport* out);
void ToProto(const ExportReport& r, v1::ExportReport* out);

DocumentComment CommentToCore(const v1::Comment& c);
// The comment a native JSON file describes, as the server keeps it (id "c<id>").
v1::Comment CommentFromCore(const DocumentComment& d);

// "dir/file.skel" -> "file".
std::string BaseName(const std::string& path);

}  // namespace skeletonlab::server
