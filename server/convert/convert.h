// Conversion between the core's types and the API's messages. With
// commands.h, the only code that includes both core headers and generated
// proto headers.
#pragma once

#include <grpcpp/support/status.h>

#include <string_view>

#include "skeletonlab/edit/edit.h"
#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"
#include "skeletonlab/v1/documents.grpc.pb.h"
#include "skeletonlab/v1/errors.pb.h"
#include "skeletonlab/v1/types.pb.h"

namespace skeletonlab::server {

namespace v1 = ::skeletonlab::v1;

Vec3 FromProto(const v1::Vec3& v);
void ToProto(const Vec3& v, v1::Vec3* out);

Node FromProto(const v1::Node& n);
void ToProto(const Node& n, v1::Node* out);

// An automatic operation's `protect_types`: unset (has == false) is the
// default (somas); a set TypeSet, empty included, is exactly its types,
// sorted and each once. INVALID_ARGUMENT (TOO_MANY_TYPES) past
// kMaxProtectedTypes distinct types.
inline constexpr std::size_t kMaxProtectedTypes = 256;
StatusOr<Protection> ProtectionFromProto(bool has, const v1::TypeSet& types);

void ToProto(const Link& l, v1::Link* out);
// INVALID_ARGUMENT for a self-link; the ends are put in order.
StatusOr<Link> FromProto(const v1::Link& l);

void ToProto(const Edit& e, v1::Delta* out);
// Structural conversion only: whether the edit applies is Apply's business.
StatusOr<Edit> FromProto(const v1::Delta& d);

void ToProto(const Skeleton& s, v1::Skeleton* out);
// INVALID_ARGUMENT for duplicate ids, self-links, links to missing nodes,
// non-finite values, negative radii or articulation flags on non-joints.
StatusOr<Skeleton> FromProto(const v1::Skeleton& s);

void ToProto(const OpReport& r, std::string_view op, v1::OpReport* out);

// The one mapping from a core Status to a grpc::Status: the same code and
// message, with ErrorInfo and SkeletonErrorDetail in the status details.
grpc::Status ToGrpc(const Status& s);
// Adds the conflicts of an undo or redo refusal to the details.
grpc::Status ToGrpc(const Status& s, const std::vector<v1::NodeConflict>& conflicts);

}  // namespace skeletonlab::server
