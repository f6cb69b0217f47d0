#include "commands.h"

#include "convert/convert.h"
#include "skeletonlab/ops/add_node.h"
#include "skeletonlab/ops/annotate.h"
#include "skeletonlab/ops/approximate.h"
#include "skeletonlab/ops/articulation.h"
#include "skeletonlab/ops/cleanup_clusters.h"
#include "skeletonlab/ops/link.h"
#include "skeletonlab/ops/merge.h"
#include "skeletonlab/ops/midpoint.h"
#include "skeletonlab/ops/move.h"
#include "skeletonlab/ops/paste.h"
#include "skeletonlab/ops/pose.h"
#include "skeletonlab/ops/prune.h"
#include "skeletonlab/ops/remove_branch.h"
#include "skeletonlab/ops/remove_nodes.h"
#include "skeletonlab/ops/remove_spurious.h"
#include "skeletonlab/ops/resample.h"
#include "skeletonlab/ops/set_radius.h"
#include "skeletonlab/ops/slide.h"
#include "skeletonlab/ops/smooth.h"
#include "skeletonlab/ops/transform.h"
#include "skeletonlab/ops/transform_all.h"
#include "skeletonlab/ops/unlink.h"
#include "mesh_commands.h"
#include "skeletonlab/v1/catalog.h"
#include "skeletonlab/text/counted.h"

namespace skeletonlab::server {
namespace {

using v1::Command;

std::vector<NodeId> Ids(const google::protobuf::RepeatedField<std::uint64_t>& ids) {
  std::vector<NodeId> out;
  out.reserve(ids.size());
  for (auto id : ids) out.push_back(NodeId{id});
  return out;
}

StatusOr<std::vector<Link>> Links(const google::protobuf::RepeatedPtrField<v1::Link>& links) {
  std::vector<Link> out;
  for (const v1::Link& l : links) {
    SKL_ASSIGN_OR_RETURN(Link link, FromProto(l));
    out.push_back(link);
  }
  return out;
}

StatusOr<Link> Branch(const Command& c, const v1::Link& l, bool present) {
  if (!present)
    return Status::InvalidArgument(OpName(c) + " needs a branch (any of its links, A-B)")
        .WithReason("NO_BRANCH");
  return FromProto(l);
}

ops::RotationSpec RotationFromProto(const v1::Rotation& r) {
  if (r.has_axis_angle())
    return ops::RotationSpec::AxisAngle(FromProto(r.axis_angle().axis()), r.axis_angle().angle());
  if (r.has_quaternion())
    return ops::RotationSpec::Quaternion(r.quaternion().w(), r.quaternion().x(),
                                         r.quaternion().y(), r.quaternion().z());
  return ops::RotationSpec::Identity();
}

template <typename Params, typename Fn>
BatchCommand Bind(Params p, Fn fn) {
  return [p = std::move(p), fn](const Skeleton& s) -> StatusOr<OpResult> { return fn(s, p); };
}

}  // namespace

std::string OpName(const Command& c) {
  const v1::Operation* op = v1::OperationOf(c);
  return op ? op->name() : std::string();
}

bool IsLongRunning(const Command& c) {
  const v1::Operation* op = v1::OperationOf(c);
  return op != nullptr && op->info.long_running();
}

StatusOr<BoundCommand> BindCommand(const Command& c, const CommandEnv& env,
                                   std::shared_ptr<std::optional<ops::Clipboard>> copied) {
  BoundCommand b;
  const v1::Operation* op = v1::OperationOf(c);
  if (op != nullptr) {
    b.op = op->name();
    b.long_running = op->info.long_running();
    if (op->info.needs_mesh()) {
      SKL_ASSIGN_OR_RETURN(BoundCommand mesh, BindMeshCommand(c, b.op, env.surface));
      mesh.long_running = b.long_running;
      return mesh;
    }
  }
  switch (c.op_case()) {
    case Command::kAddNode: {
      const auto& m = c.add_node();
      ops::AddNodeParams p;
      if (m.has_anchor()) p.anchor = NodeId{m.anchor()};
      p.position = FromProto(m.position());
      if (m.has_radius()) p.radius = m.radius();
      b.run = Bind(p, ops::AddNode);
      break;
    }
    case Command::kMove: {
      const auto& m = c.move();
      ops::MoveParams p;
      p.nodes = Ids(m.nodes());
      p.translation = FromProto(m.translation());
      p.keep_inside = m.keep_inside();
      const SurfaceQuery* surface = env.surface;
      b.run = [p, surface](const Skeleton& s) { return ops::Move(s, p, surface); };
      break;
    }
    case Command::kTransform: {
      const auto& m = c.transform();
      ops::TransformParams p;
      p.nodes = Ids(m.nodes());
      p.rotation = RotationFromProto(m.rotation());
      if (m.has_pivot()) p.pivot = FromProto(m.pivot());
      p.translation = FromProto(m.translation());
      b.run = Bind(p, ops::Transform);
      break;
    }
    case Command::kSetRadius: {
      const auto& m = c.set_radius();
      ops::SetRadiusParams p;
      p.nodes = Ids(m.nodes());
      p.mode = m.mode() == v1::SetRadiusOp::SCALE ? ops::RadiusMode::kScale
               : m.mode() == v1::SetRadiusOp::ADD ? ops::RadiusMode::kAdd
                                                  : ops::RadiusMode::kSet;
      p.value = m.value();
      b.run = Bind(p, ops::SetRadius);
      break;
    }
    case Command::kMidpoint: {
      ops::MidpointParams p{NodeId{c.midpoint().a()}, NodeId{c.midpoint().b()}};
      b.run = Bind(p, ops::Midpoint);
      break;
    }
    case Command::kSlide: {
      ops::SlideParams p;
      p.joint = NodeId{c.slide().node()};
      p.t = c.slide().t();
      b.run = Bind(p, ops::Slide);
      break;
    }
    case Command::kRemove: {
      const auto& m = c.remove();
      ops::RemoveNodesParams p;
      p.nodes = Ids(m.nodes());
      if (m.policy() == v1::RemoveOp::TRANSFER)
        p.branching = ops::BranchingPolicy::Transfer(NodeId{m.transfer_to()});
      b.run = Bind(p, ops::RemoveNodes);
      break;
    }
    case Command::kCopy: {
      ops::CopyParams p;
      p.nodes = Ids(c.copy().nodes());
      p.source = NodeId{c.copy().source()};
      b.run = [p, copied](const Skeleton& s) -> StatusOr<OpResult> {
        SKL_ASSIGN_OR_RETURN(ops::Clipboard clip, ops::Copy(s, p));
        OpResult r;
        r.report.summary = "copied " + Counted(clip.nodes.size(), "node", "nodes");
        r.report.values.emplace_back("nodes", static_cast<double>(clip.nodes.size()));
        *copied = std::move(clip);
        return r;
      };
      break;
    }
    case Command::kPaste: {
      std::shared_ptr<const ops::Clipboard> clip = env.clipboard;
      ops::PasteParams p;
      p.destination = NodeId{c.paste().destination()};
      p.rotation = RotationFromProto(c.paste().rotation());
      b.run = [p, clip, copied](const Skeleton& s) mutable -> StatusOr<OpResult> {
        // A copy earlier in the same batch is pasted, else the stored clipboard.
        if (copied->has_value()) {
          p.clipboard = **copied;
        } else if (clip) {
          p.clipboard = *clip;
        } else {
          return Status::FailedPrecondition("the clipboard is empty: copy something first")
              .WithReason("CLIPBOARD_EMPTY");
        }
        return ops::Paste(s, p);
      };
      break;
    }
    case Command::kMerge: {
      ops::MergeParams p;
      p.a = NodeId{c.merge().a()};
      p.b = NodeId{c.merge().b()};
      p.position = c.merge().position() == v1::MergeOp::KEEP_A ? ops::MergePosition::kKeepA
                                                               : ops::MergePosition::kMidpoint;
      b.run = Bind(p, ops::Merge);
      break;
    }
    case Command::kLink: {
      ops::LinkParams p{NodeId{c.link().a()}, NodeId{c.link().b()}};
      b.run = Bind(p, ops::LinkNodes);
      break;
    }
    case Command::kUnlink: {
      ops::UnlinkParams p{NodeId{c.unlink().a()}, NodeId{c.unlink().b()}};
      b.run = Bind(p, ops::UnlinkNodes);
      break;
    }
    case Command::kArticulation: {
      ops::ArticulationParams p;
      p.nodes = Ids(c.articulation().nodes());
      p.on = c.articulation().on();
      b.run = Bind(p, ops::SetArticulation);
      break;
    }
    case Command::kSetType: {
      ops::SetTypeParams p;
      p.nodes = Ids(c.set_type().nodes());
      p.type = c.set_type().type();
      b.run = Bind(p, ops::SetType);
      break;
    }
    case Command::kTag:
    case Command::kUntag: {
      const bool add = c.op_case() == Command::kTag;
      ops::TagParams p;
      p.nodes = Ids(add ? c.tag().nodes() : c.untag().nodes());
      p.tag = add ? c.tag().tag() : c.untag().tag();
      p.add = add;
      b.run = Bind(p, ops::SetTag);
      break;
    }
    case Command::kLock:
    case Command::kUnlock: {
      const bool lock = c.op_case() == Command::kLock;
      ops::LockParams p;
      p.nodes = Ids(lock ? c.lock().nodes() : c.unlock().nodes());
      p.locked = lock;
      b.run = Bind(p, ops::SetLock);
      break;
    }
    case Command::kPrune: {
      ops::PruneParams p;
      SKL_ASSIGN_OR_RETURN(p.branch, Branch(c, c.prune().branch(), c.prune().has_branch()));
      SKL_ASSIGN_OR_RETURN(p.protect, ProtectionFromProto(c.prune().has_protect_types(), c.prune().protect_types()));
      b.run = Bind(p, ops::Prune);
      break;
    }
    case Command::kRemoveBranch: {
      const auto& m = c.remove_branch();
      ops::RemoveBranchParams p;
      SKL_ASSIGN_OR_RETURN(p.branch, Branch(c, m.branch(), m.has_branch()));
      p.internal_policy = m.policy() == v1::RemoveBranchOp::KEEP_START
                              ? ops::InternalBranchPolicy::kKeepStart
                          : m.policy() == v1::RemoveBranchOp::KEEP_END
                              ? ops::InternalBranchPolicy::kKeepEnd
                              : ops::InternalBranchPolicy::kMergeMidpoint;
      SKL_ASSIGN_OR_RETURN(p.protect, ProtectionFromProto(m.has_protect_types(), m.protect_types()));
      b.run = Bind(p, ops::RemoveBranch);
      break;
    }
    case Command::kRemoveSpurious: {
      const auto& m = c.remove_spurious();
      ops::RemoveSpuriousParams p;
      SKL_ASSIGN_OR_RETURN(p.branches, Links(m.branches()));
      if (m.has_scale()) p.scale = m.scale();
      SKL_ASSIGN_OR_RETURN(p.protect, ProtectionFromProto(m.has_protect_types(), m.protect_types()));
      b.run = Bind(p, ops::RemoveSpurious);
      break;
    }
    case Command::kResample: {
      const auto& m = c.resample();
      ops::ResampleParams p;
      SKL_ASSIGN_OR_RETURN(p.branches, Links(m.branches()));
      if (p.branches.empty() && !m.all())
        return Status::InvalidArgument("resample needs branches, or all").WithReason("NO_BRANCH");
      switch (m.target_case()) {
        case v1::ResampleOp::kCount:
          p.mode = ops::ResampleMode::kCount;
          p.count = m.count();
          break;
        case v1::ResampleOp::kSpacing:
          p.mode = ops::ResampleMode::kSpacing;
          p.spacing = m.spacing();
          break;
        case v1::ResampleOp::kPercentage:
          p.mode = ops::ResampleMode::kPercentage;
          p.percentage = m.percentage();
          break;
        case v1::ResampleOp::TARGET_NOT_SET:
          return Status::InvalidArgument("resample needs a count, a spacing or a percentage")
              .WithReason("NO_TARGET");
      }
      p.curve = m.smooth_curve() ? ops::ResampleCurve::kCatmullRom : ops::ResampleCurve::kPolyline;
      SKL_ASSIGN_OR_RETURN(p.protect, ProtectionFromProto(m.has_protect_types(), m.protect_types()));
      b.run = Bind(p, ops::Resample);
      break;
    }
    case Command::kApproximate: {
      const auto& m = c.approximate();
      ops::ApproximateParams p;
      SKL_ASSIGN_OR_RETURN(p.branches, Links(m.branches()));
      if (p.branches.empty() && !m.all())
        return Status::InvalidArgument("approximate needs branches, or all").WithReason("NO_BRANCH");
      p.method = m.method() == v1::ApproximateOp::RADIUS_DISTANCE
                     ? ops::ApproximateMethod::kRadiusDistance
                     : ops::ApproximateMethod::kDouglasPeucker;
      if (m.has_tolerance()) p.tolerance = m.tolerance();
      if (m.has_scale()) p.scale = m.scale();
      SKL_ASSIGN_OR_RETURN(p.protect, ProtectionFromProto(m.has_protect_types(), m.protect_types()));
      b.run = Bind(p, ops::Approximate);
      break;
    }
    case Command::kSmooth: {
      const auto& m = c.smooth();
      ops::SmoothParams p;
      SKL_ASSIGN_OR_RETURN(p.branches, Links(m.branches()));
      if (m.has_iterations()) p.iterations = static_cast<int>(m.iterations());
      if (m.has_strength()) p.strength = m.strength();
      p.radii = m.radii();
      SKL_ASSIGN_OR_RETURN(p.protect, ProtectionFromProto(m.has_protect_types(), m.protect_types()));
      b.run = Bind(p, ops::Smooth);
      break;
    }
    case Command::kCleanupClusters: {
      ops::CleanupClustersParams p;
      if (c.cleanup_clusters().has_scale()) p.scale = c.cleanup_clusters().scale();
      SKL_ASSIGN_OR_RETURN(p.protect, ProtectionFromProto(c.cleanup_clusters().has_protect_types(), c.cleanup_clusters().protect_types()));
      b.run = Bind(p, ops::CleanupClusters);
      break;
    }
    case Command::kPose: {
      ops::PoseParams p;
      p.node = NodeId{c.pose().node()};
      p.rotation = RotationFromProto(c.pose().rotation());
      b.run = Bind(p, ops::Pose);
      break;
    }
    case Command::kTransformAll: {
      const auto& m = c.transform_all();
      ops::TransformAllParams p;
      p.rotation = RotationFromProto(m.rotation());
      p.translation = FromProto(m.translation());
      if (m.has_scale()) p.scale = m.scale();
      if (m.has_pivot()) p.pivot = FromProto(m.pivot());
      b.run = Bind(p, ops::TransformAll);
      break;
    }
    case Command::OP_NOT_SET:
      return Status::InvalidArgument("a command without an operation").WithReason("NO_OPERATION");
    default:
      return Status::Internal("the server has no binding for " + b.op);
  }
  return b;
}

}  // namespace skeletonlab::server
