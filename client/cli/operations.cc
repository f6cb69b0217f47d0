#include "operations.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace skeletonlab::cli {
namespace {

using Cmd = v1::Command;
using LinkList = std::vector<std::pair<std::uint64_t, std::uint64_t>>;

std::string Dashed(const std::string& name) { return "--" + name; }

OpOption Flag(std::string name, std::string help, std::function<void(Cmd*, bool)> set) {
  std::string what = Dashed(name);
  return {{name, "", std::move(help)}, [set, what](Cmd* c, const std::string& v) {
            set(c, ParseBool(v, what));
          }};
}

OpOption Ids(std::string name, std::string help,
             std::function<void(Cmd*, const std::vector<std::uint64_t>&)> set) {
  std::string what = Dashed(name);
  return {{name, "IDS", std::move(help), /*repeatable=*/true},
          [set, what](Cmd* c, const std::string& v) { set(c, ParseIds(v, what)); }};
}

OpOption Id(std::string name, std::string help, std::function<void(Cmd*, std::uint64_t)> set) {
  std::string what = Dashed(name);
  return {{name, "ID", std::move(help)},
          [set, what](Cmd* c, const std::string& v) { set(c, ParseId(v, what)); }};
}

// --nodes A,B for the two-node operations.
OpOption Pair(std::function<void(Cmd*, std::uint64_t, std::uint64_t)> set) {
  return {{"nodes", "A,B", "the two nodes"}, [set](Cmd* c, const std::string& v) {
            std::vector<std::uint64_t> ids = ParseIds(v, "--nodes");
            if (ids.size() != 2)
              throw UsageError("--nodes: needs exactly two node ids, such as 3,5");
            set(c, ids[0], ids[1]);
          }};
}

OpOption Number(std::string name, std::string placeholder, std::string help,
                std::function<void(Cmd*, double)> set) {
  std::string what = Dashed(name);
  return {{name, std::move(placeholder), std::move(help)},
          [set, what](Cmd* c, const std::string& v) { set(c, ParseDouble(v, what)); }};
}

OpOption Count(std::string name, std::string help, std::function<void(Cmd*, std::uint32_t)> set) {
  std::string what = Dashed(name);
  return {{name, "N", std::move(help)}, [set, what](Cmd* c, const std::string& v) {
            std::uint64_t n = ParseUint(v, what);
            if (n > 0xffffffffu) throw UsageError(what + ": " + v + " is too large");
            set(c, static_cast<std::uint32_t>(n));
          }};
}

OpOption Vector(std::string name, std::string help, std::function<v1::Vec3*(Cmd*)> get) {
  std::string what = Dashed(name);
  return {{name, "X,Y,Z", std::move(help)}, [get, what](Cmd* c, const std::string& v) {
            std::vector<double> xyz = ParseNumbers(v, 3, what);
            v1::Vec3* out = get(c);
            out->set_x(xyz[0]);
            out->set_y(xyz[1]);
            out->set_z(xyz[2]);
          }};
}

OpOption Choice(std::string name, std::vector<std::string> names, std::string help,
                std::function<void(Cmd*, std::size_t)> set) {
  std::string what = Dashed(name);
  std::string placeholder;
  for (const std::string& n : names) placeholder += (placeholder.empty() ? "" : "|") + n;
  return {{name, placeholder, std::move(help)}, [set, what, names](Cmd* c, const std::string& v) {
            set(c, ParseChoice(v, names, what));
          }};
}

OpOption Branch(std::function<v1::Link*(Cmd*)> get) {
  return {{"branch", "A-B", "the branch, by any one of its links"},
          [get](Cmd* c, const std::string& v) {
            auto [a, b] = ParseLink(v, "--branch");
            v1::Link* l = get(c);
            l->set_a(a);
            l->set_b(b);
          }};
}

// --branch and --branches for operations on several branches (both append).
std::vector<OpOption> Branches(std::function<void(Cmd*, const LinkList&)> add) {
  auto set = [add](const char* what) {
    return [add, what](Cmd* c, const std::string& v) { add(c, ParseLinks(v, what)); };
  };
  return {{{"branch", "A-B[,C-D...]", "branches, by any one of their links", true},
           set("--branch")},
          {{"branches", "A-B[,C-D...]", "the same as --branch", true}, set("--branches")}};
}

void AddLinks(google::protobuf::RepeatedPtrField<v1::Link>* out, const LinkList& links) {
  for (auto [a, b] : links) {
    v1::Link* l = out->Add();
    l->set_a(a);
    l->set_b(b);
  }
}

void AddIds(google::protobuf::RepeatedField<std::uint64_t>* out,
            const std::vector<std::uint64_t>& ids) {
  for (std::uint64_t id : ids) out->Add(id);
}

// --axis/--angle/--degrees or --quaternion.
std::vector<OpOption> RotationOptions(std::function<v1::Rotation*(Cmd*)> get) {
  return {
      Vector("axis", "rotation axis (need not be unit length)",
             [get](Cmd* c) { return get(c)->mutable_axis_angle()->mutable_axis(); }),
      Number("angle", "RADIANS", "rotation angle about --axis, counter-clockwise",
             [get](Cmd* c, double a) { get(c)->mutable_axis_angle()->set_angle(a); }),
      Number("degrees", "DEG", "rotation angle in degrees (instead of --angle)",
             [get](Cmd* c, double d) {
               get(c)->mutable_axis_angle()->set_angle(d * 3.14159265358979323846 / 180.0);
             }),
      {{"quaternion", "W,X,Y,Z", "rotation as a unit quaternion (instead of --axis)"},
       [get](Cmd* c, const std::string& v) {
         std::vector<double> q = ParseNumbers(v, 4, "--quaternion");
         v1::Quaternion* out = get(c)->mutable_quaternion();
         out->set_w(q[0]);
         out->set_x(q[1]);
         out->set_y(q[2]);
         out->set_z(q[3]);
       }},
  };
}

void ValidateRotation(const ParsedArgs& a, bool required) {
  bool axis = a.Has("axis"), angle = a.Has("angle") || a.Has("degrees"), quat = a.Has("quaternion");
  if (a.Has("angle") && a.Has("degrees")) throw UsageError("give --angle or --degrees, not both");
  if (quat && (axis || angle))
    throw UsageError("give a rotation as --axis with --angle (or --degrees), or as --quaternion");
  if (axis != angle) throw UsageError("--axis and --angle (or --degrees) go together");
  if (required && !axis && !quat)
    throw UsageError("needs a rotation: --axis X,Y,Z with --angle RADIANS, or --quaternion W,X,Y,Z");
}

void Exclusive(const ParsedArgs& a, const std::vector<std::string>& names) {
  std::string given;
  int n = 0;
  for (const std::string& name : names)
    if (a.Has(name)) {
      given += (n++ ? " and --" : "--") + name;
    }
  if (n > 1) throw UsageError(given + " exclude each other");
}

void Require(const ParsedArgs& a, const std::string& name, const std::string& why) {
  if (!a.Has(name)) throw UsageError("needs --" + name + " " + why);
}

void RequireBranchesOrAll(const ParsedArgs& a) {
  bool branches = a.Has("branch") || a.Has("branches");
  if (branches && a.Has("all")) throw UsageError("give --branch or --all, not both");
  if (!branches && !a.Has("all"))
    throw UsageError("needs --branch A-B (one or more branches) or --all (every branch)");
}

void NoBranchesWithAll(const ParsedArgs& a) {
  if ((a.Has("branch") || a.Has("branches")) && a.Has("all"))
    throw UsageError("give --branch or --all, not both");
}

OpOption AllFlag(std::string help, std::function<void(Cmd*, bool)> set) {
  return Flag("all", std::move(help), std::move(set));
}

std::vector<OpSpec> MakeOperations() {
  std::vector<OpSpec> ops;
  auto add = [&ops](OpSpec s) { ops.push_back(std::move(s)); };

  // Node mode (SPEC 3.1).
  add({"add-node", "a new node linked to --anchor (without one only in an empty document)", "node",
       false,
       {Id("anchor", "the node the new one links to",
           [](Cmd* c, std::uint64_t v) { c->mutable_add_node()->set_anchor(v); }),
        Vector("position", "where the new node goes (required)",
               [](Cmd* c) { return c->mutable_add_node()->mutable_position(); }),
        Number("radius", "R", "ball radius (default: the anchor's)",
               [](Cmd* c, double r) { c->mutable_add_node()->set_radius(r); })},
       [](Cmd* c) { c->mutable_add_node(); },
       [](const ParsedArgs& a) { Require(a, "position", "X,Y,Z"); }});
  add({"move", "translate nodes", "node", false,
       {Ids("nodes", "the nodes to move",
            [](Cmd* c, const auto& ids) { AddIds(c->mutable_move()->mutable_nodes(), ids); }),
        Vector("translation", "the displacement",
               [](Cmd* c) { return c->mutable_move()->mutable_translation(); }),
        Flag("keep-inside", "refuse if a node would leave the document's mesh",
             [](Cmd* c, bool v) { c->mutable_move()->set_keep_inside(v); })},
       [](Cmd* c) { c->mutable_move(); },
       [](const ParsedArgs& a) {
         Require(a, "nodes", "IDS");
         Require(a, "translation", "X,Y,Z");
       }});
  {
    OpSpec s{"transform", "rigid motion of nodes: rotate about the pivot, then translate", "node",
             false,
             {Ids("nodes", "the nodes to move",
                  [](Cmd* c, const auto& ids) {
                    AddIds(c->mutable_transform()->mutable_nodes(), ids);
                  }),
              Vector("pivot", "centre of the rotation (default: the nodes' centroid)",
                     [](Cmd* c) { return c->mutable_transform()->mutable_pivot(); }),
              Vector("translation", "applied after the rotation",
                     [](Cmd* c) { return c->mutable_transform()->mutable_translation(); })},
             [](Cmd* c) { c->mutable_transform(); },
             [](const ParsedArgs& a) {
               Require(a, "nodes", "IDS");
               ValidateRotation(a, false);
               if (!a.Has("axis") && !a.Has("quaternion") && !a.Has("translation"))
                 throw UsageError("needs a rotation (--axis with --angle, or --quaternion) or --translation");
             }};
    for (OpOption& o : RotationOptions([](Cmd* c) { return c->mutable_transform()->mutable_rotation(); }))
      s.options.push_back(std::move(o));
    add(std::move(s));
  }
  add({"set-radius", "set, scale or add to the radii of nodes", "node", false,
       {Ids("nodes", "the nodes",
            [](Cmd* c, const auto& ids) { AddIds(c->mutable_set_radius()->mutable_nodes(), ids); }),
        Choice("mode", {"set", "scale", "add"}, "how --value applies (default set)",
               [](Cmd* c, std::size_t i) {
                 static const v1::SetRadiusOp::Mode kModes[] = {
                     v1::SetRadiusOp::SET, v1::SetRadiusOp::SCALE, v1::SetRadiusOp::ADD};
                 c->mutable_set_radius()->set_mode(kModes[i]);
               }),
        Number("value", "V", "the radius, factor or increment (model units for set and add)",
               [](Cmd* c, double v) { c->mutable_set_radius()->set_value(v); })},
       [](Cmd* c) { c->mutable_set_radius(); },
       [](const ParsedArgs& a) {
         Require(a, "nodes", "IDS");
         Require(a, "value", "V");
       }});
  add({"midpoint", "a new node halfway between two linked nodes", "node", false,
       {Pair([](Cmd* c, std::uint64_t a, std::uint64_t b) {
         c->mutable_midpoint()->set_a(a);
         c->mutable_midpoint()->set_b(b);
       })},
       [](Cmd* c) { c->mutable_midpoint(); },
       [](const ParsedArgs& a) { Require(a, "nodes", "A,B"); }});
  add({"slide", "move a joint along the segment between its two neighbours", "node", false,
       {Id("node", "the joint", [](Cmd* c, std::uint64_t v) { c->mutable_slide()->set_node(v); }),
        Number("t", "T", "position in [0, 1]; 0 at the neighbour with the smaller id",
               [](Cmd* c, double t) { c->mutable_slide()->set_t(t); })},
       [](Cmd* c) { c->mutable_slide(); },
       [](const ParsedArgs& a) {
         Require(a, "node", "ID");
         Require(a, "t", "T");
       }});
  add({"remove", "remove nodes (joints are bridged; see --policy for branching nodes)", "node",
       false,
       {Ids("nodes", "the nodes, removed in this order",
            [](Cmd* c, const auto& ids) { AddIds(c->mutable_remove()->mutable_nodes(), ids); }),
        Choice("policy", {"detach", "transfer"},
               "branching nodes: detach (drop their leaf-ending branches) or transfer their links "
               "to --to (default detach)",
               [](Cmd* c, std::size_t i) {
                 c->mutable_remove()->set_policy(i == 0 ? v1::RemoveOp::DETACH
                                                        : v1::RemoveOp::TRANSFER);
               }),
        Id("to", "with --policy transfer: the neighbour that receives the links",
           [](Cmd* c, std::uint64_t v) {
             c->mutable_remove()->set_transfer_to(v);
             c->mutable_remove()->set_policy(v1::RemoveOp::TRANSFER);
           })},
       [](Cmd* c) { c->mutable_remove(); },
       [](const ParsedArgs& a) {
         Require(a, "nodes", "IDS");
         if (a.Has("policy") && ParseChoice(a.Get("policy"), {"detach", "transfer"}, "--policy") == 1 &&
             !a.Has("to"))
           throw UsageError("--policy transfer needs --to ID (the neighbour receiving the links)");
         if (a.Has("to") && a.Has("policy") &&
             ParseChoice(a.Get("policy"), {"detach", "transfer"}, "--policy") == 0)
           throw UsageError("--to goes with --policy transfer");
       }});
  add({"copy", "copy connected nodes to your clipboard (shared across documents)", "node", false,
       {Ids("nodes", "the nodes (connected)",
            [](Cmd* c, const auto& ids) { AddIds(c->mutable_copy()->mutable_nodes(), ids); }),
        Id("source", "one of --nodes: the node that lands on the paste destination",
           [](Cmd* c, std::uint64_t v) { c->mutable_copy()->set_source(v); })},
       [](Cmd* c) { c->mutable_copy(); },
       [](const ParsedArgs& a) {
         Require(a, "nodes", "IDS");
         Require(a, "source", "ID");
       }});
  {
    OpSpec s{"paste", "insert your clipboard so that its source merges into --destination",
             "node", false,
             {Id("destination", "the node the clipboard's source merges into",
                 [](Cmd* c, std::uint64_t v) { c->mutable_paste()->set_destination(v); })},
             [](Cmd* c) { c->mutable_paste(); },
             [](const ParsedArgs& a) {
               Require(a, "destination", "ID");
               ValidateRotation(a, false);
             }};
    for (OpOption& o : RotationOptions([](Cmd* c) { return c->mutable_paste()->mutable_rotation(); }))
      s.options.push_back(std::move(o));
    add(std::move(s));
  }
  add({"merge", "merge the second node into the first (not linked); it inherits the links", "node",
       false,
       {Pair([](Cmd* c, std::uint64_t a, std::uint64_t b) {
          c->mutable_merge()->set_a(a);
          c->mutable_merge()->set_b(b);
        }),
        Choice("position", {"midpoint", "keep-a"}, "where the merged node goes (default midpoint)",
               [](Cmd* c, std::size_t i) {
                 c->mutable_merge()->set_position(i == 0 ? v1::MergeOp::MIDPOINT
                                                         : v1::MergeOp::KEEP_A);
               })},
       [](Cmd* c) { c->mutable_merge(); },
       [](const ParsedArgs& a) { Require(a, "nodes", "A,B"); }});
  add({"link", "link two distinct, unlinked nodes", "node", false,
       {Pair([](Cmd* c, std::uint64_t a, std::uint64_t b) {
         c->mutable_link()->set_a(a);
         c->mutable_link()->set_b(b);
       })},
       [](Cmd* c) { c->mutable_link(); },
       [](const ParsedArgs& a) { Require(a, "nodes", "A,B"); }});
  add({"unlink", "delete a link (refused if the skeleton would split)", "node", false,
       {Pair([](Cmd* c, std::uint64_t a, std::uint64_t b) {
         c->mutable_unlink()->set_a(a);
         c->mutable_unlink()->set_b(b);
       })},
       [](Cmd* c) { c->mutable_unlink(); },
       [](const ParsedArgs& a) { Require(a, "nodes", "A,B"); }});
  add({"articulation", "mark joints as articulations (--off clears the flag)", "node", false,
       {Ids("nodes", "the joints",
            [](Cmd* c, const auto& ids) {
              AddIds(c->mutable_articulation()->mutable_nodes(), ids);
            }),
        Flag("on", "set the flag (the default)",
             [](Cmd* c, bool v) { c->mutable_articulation()->set_on(v); }),
        Flag("off", "clear the flag", [](Cmd* c, bool v) { c->mutable_articulation()->set_on(!v); })},
       [](Cmd* c) { c->mutable_articulation()->set_on(true); },
       [](const ParsedArgs& a) {
         Require(a, "nodes", "IDS");
         Exclusive(a, {"on", "off"});
       }});

  // Branch mode (SPEC 3.2).
  add({"prune", "remove the leaf of a leaf-ending branch", "branch", false,
       {Branch([](Cmd* c) { return c->mutable_prune()->mutable_branch(); })},
       [](Cmd* c) { c->mutable_prune(); },
       [](const ParsedArgs& a) { Require(a, "branch", "A-B"); }});
  add({"remove-branch", "remove a branch (internal: its ends merge per --policy)", "branch", false,
       {Branch([](Cmd* c) { return c->mutable_remove_branch()->mutable_branch(); }),
        Choice("policy", {"merge-midpoint", "keep-start", "keep-end"},
               "internal branches: where the two ends merge (default merge-midpoint)",
               [](Cmd* c, std::size_t i) {
                 static const v1::RemoveBranchOp::InternalPolicy kPolicies[] = {
                     v1::RemoveBranchOp::MERGE_MIDPOINT, v1::RemoveBranchOp::KEEP_START,
                     v1::RemoveBranchOp::KEEP_END};
                 c->mutable_remove_branch()->set_policy(kPolicies[i]);
               })},
       [](Cmd* c) { c->mutable_remove_branch(); },
       [](const ParsedArgs& a) { Require(a, "branch", "A-B"); }});
  {
    OpSpec s{"remove-spurious",
             "remove every branch whose end balls intersect, shortest first, until none is left",
             "branch", false,
             {Number("scale", "S", "ends closer than S x (r1 + r2) intersect (default 1.0)",
                     [](Cmd* c, double v) { c->mutable_remove_spurious()->set_scale(v); }),
              AllFlag("every branch (the default)", [](Cmd*, bool) {})},
             [](Cmd* c) { c->mutable_remove_spurious(); }, NoBranchesWithAll};
    std::size_t at = 0;
    for (OpOption& o : Branches([](Cmd* c, const LinkList& l) {
           AddLinks(c->mutable_remove_spurious()->mutable_branches(), l);
         }))
      s.options.insert(s.options.begin() + static_cast<long>(at++), std::move(o));
    add(std::move(s));
  }
  {
    OpSpec s{"resample", "arc-length resampling of branches (ends and articulations kept)",
             "branch", false,
             {AllFlag("every branch", [](Cmd* c, bool v) { c->mutable_resample()->set_all(v); }),
              Count("count", "nodes per branch, ends included",
                    [](Cmd* c, std::uint32_t n) { c->mutable_resample()->set_count(n); }),
              Number("spacing", "D", "distance between consecutive nodes (model units)",
                     [](Cmd* c, double v) { c->mutable_resample()->set_spacing(v); }),
              Number("percentage", "P", "percentage of the current node count (100 = unchanged)",
                     [](Cmd* c, double v) { c->mutable_resample()->set_percentage(v); }),
              Flag("smooth-curve", "sample a smooth curve through the nodes, not the polyline",
                   [](Cmd* c, bool v) { c->mutable_resample()->set_smooth_curve(v); })},
             [](Cmd* c) { c->mutable_resample(); },
             [](const ParsedArgs& a) {
               RequireBranchesOrAll(a);
               Exclusive(a, {"count", "spacing", "percentage"});
               if (!a.Has("count") && !a.Has("spacing") && !a.Has("percentage"))
                 throw UsageError("needs --count N, --spacing D or --percentage P");
             }};
    std::size_t at = 0;
    for (OpOption& o : Branches([](Cmd* c, const LinkList& l) {
           AddLinks(c->mutable_resample()->mutable_branches(), l);
         }))
      s.options.insert(s.options.begin() + static_cast<long>(at++), std::move(o));
    add(std::move(s));
  }
  {
    OpSpec s{"approximate", "keep a subset of each branch's nodes (ends and articulations kept)",
             "branch", false,
             {AllFlag("every branch", [](Cmd* c, bool v) { c->mutable_approximate()->set_all(v); }),
              Choice("method", {"douglas-peucker", "radius-distance"},
                     "simplification method (default douglas-peucker)",
                     [](Cmd* c, std::size_t i) {
                       c->mutable_approximate()->set_method(
                           i == 0 ? v1::ApproximateOp::DOUGLAS_PEUCKER
                                  : v1::ApproximateOp::RADIUS_DISTANCE);
                     }),
              Number("tolerance", "T",
                     "douglas-peucker: model units (default relative to the branch's radii)",
                     [](Cmd* c, double v) { c->mutable_approximate()->set_tolerance(v); }),
              Number("scale", "S",
                     "radius-distance: drop nodes closer than S x (sum of radii) (default 1.0)",
                     [](Cmd* c, double v) { c->mutable_approximate()->set_scale(v); })},
             [](Cmd* c) { c->mutable_approximate(); }, RequireBranchesOrAll};
    std::size_t at = 0;
    for (OpOption& o : Branches([](Cmd* c, const LinkList& l) {
           AddLinks(c->mutable_approximate()->mutable_branches(), l);
         }))
      s.options.insert(s.options.begin() + static_cast<long>(at++), std::move(o));
    add(std::move(s));
  }
  {
    OpSpec s{"smooth", "Laplacian smoothing of joint positions (ends and articulations fixed)",
             "branch", false,
             {AllFlag("every branch (the default)", [](Cmd*, bool) {}),
              Count("iterations", "passes (default 1)",
                    [](Cmd* c, std::uint32_t n) { c->mutable_smooth()->set_iterations(n); }),
              Number("strength", "S", "in (0, 1] (default 0.5)",
                     [](Cmd* c, double v) { c->mutable_smooth()->set_strength(v); }),
              Flag("radii", "smooth the radii too",
                   [](Cmd* c, bool v) { c->mutable_smooth()->set_radii(v); })},
             [](Cmd* c) { c->mutable_smooth(); }, NoBranchesWithAll};
    std::size_t at = 0;
    for (OpOption& o : Branches([](Cmd* c, const LinkList& l) {
           AddLinks(c->mutable_smooth()->mutable_branches(), l);
         }))
      s.options.insert(s.options.begin() + static_cast<long>(at++), std::move(o));
    add(std::move(s));
  }
  add({"cleanup-clusters", "thin clusters of nodes crowded around branching nodes", "branch", false,
       {Number("scale", "S", "nodes closer than S x (sum of radii) crowd (default 0.85)",
               [](Cmd* c, double v) { c->mutable_cleanup_clusters()->set_scale(v); })},
       [](Cmd* c) { c->mutable_cleanup_clusters(); }, nullptr});

  // Skeleton-wide, with the document's mesh (SPEC 3.3).
  add({"fix-external", "move every node outside the mesh inside (needs a mesh)", "mesh", true,
       {Number("epsilon", "E",
               "extra depth, model units (default 1e-3 x the mesh's bounding-box diagonal)",
               [](Cmd* c, double v) { c->mutable_fix_external()->set_epsilon(v); })},
       [](Cmd* c) { c->mutable_fix_external(); }, nullptr});
  add({"recenter", "move nodes to the centre of the local cross-section (needs a mesh)", "mesh",
       true,
       {Choice("method", {"iterative", "ellipse-fit", "sqem", "cutting-plane"},
               "algorithm (default iterative)",
               [](Cmd* c, std::size_t i) {
                 static const v1::RecenterOp::Method kMethods[] = {
                     v1::RecenterOp::ITERATIVE, v1::RecenterOp::ELLIPSE_FIT, v1::RecenterOp::SQEM,
                     v1::RecenterOp::CUTTING_PLANE};
                 c->mutable_recenter()->set_method(kMethods[i]);
               }),
        Ids("nodes", "the nodes (default all)",
            [](Cmd* c, const auto& ids) { AddIds(c->mutable_recenter()->mutable_nodes(), ids); }),
        Count("rays", "iterative: ray directions in the plane (default 16)",
              [](Cmd* c, std::uint32_t n) { c->mutable_recenter()->set_rays(n); }),
        Count("iterations", "iterative: passes (default 1)",
              [](Cmd* c, std::uint32_t n) { c->mutable_recenter()->set_iterations(n); }),
        Number("z-score-limit", "Z", "sqem: outlier filter (default 1.96)",
               [](Cmd* c, double v) { c->mutable_recenter()->set_z_score_limit(v); }),
        Flag("update-radii", "set radii from the section too (the default)",
             [](Cmd* c, bool v) { c->mutable_recenter()->set_update_radii(v); }),
        Flag("no-update-radii", "keep the radii",
             [](Cmd* c, bool v) { c->mutable_recenter()->set_update_radii(!v); }),
        Flag("protect-branching-zones",
             "nodes inside a branching node's ball keep their position, then are interpolated",
             [](Cmd* c, bool v) { c->mutable_recenter()->set_protect_branching_zones(v); })},
       [](Cmd* c) { c->mutable_recenter(); },
       [](const ParsedArgs& a) { Exclusive(a, {"update-radii", "no-update-radii"}); }});
  add({"estimate-radii", "radius = distance to the closest surface point (needs a mesh)", "mesh",
       true,
       {Ids("nodes", "the nodes (default all)",
            [](Cmd* c, const auto& ids) {
              AddIds(c->mutable_estimate_radii()->mutable_nodes(), ids);
            })},
       [](Cmd* c) { c->mutable_estimate_radii(); }, nullptr});
  {
    OpSpec s{"pose", "rotate the part of a leaf-ending branch beyond its pivot (articulation)",
             "mesh", false,
             {Id("node", "an articulation or a leaf",
                 [](Cmd* c, std::uint64_t v) { c->mutable_pose()->set_node(v); })},
             [](Cmd* c) { c->mutable_pose(); },
             [](const ParsedArgs& a) {
               Require(a, "node", "ID");
               ValidateRotation(a, true);
             }};
    for (OpOption& o : RotationOptions([](Cmd* c) { return c->mutable_pose()->mutable_rotation(); }))
      s.options.push_back(std::move(o));
    add(std::move(s));
  }
  {
    OpSpec s{"transform-all", "move the whole skeleton: scale and rotate about the pivot, translate",
             "mesh", false,
             {Vector("translation", "applied last",
                     [](Cmd* c) { return c->mutable_transform_all()->mutable_translation(); }),
              Number("scale", "S", "uniform scale factor, > 0 (default 1)",
                     [](Cmd* c, double v) { c->mutable_transform_all()->set_scale(v); }),
              Vector("pivot", "centre of scale and rotation (default: the centroid)",
                     [](Cmd* c) { return c->mutable_transform_all()->mutable_pivot(); })},
             [](Cmd* c) { c->mutable_transform_all(); },
             [](const ParsedArgs& a) {
               ValidateRotation(a, false);
               if (!a.Has("axis") && !a.Has("quaternion") && !a.Has("translation") &&
                   !a.Has("scale"))
                 throw UsageError("needs a rotation, --translation or --scale");
             }};
    for (OpOption& o : RotationOptions([](Cmd* c) { return c->mutable_transform_all()->mutable_rotation(); }))
      s.options.push_back(std::move(o));
    add(std::move(s));
  }
  add({"align-to-mesh", "match centroid, principal axes and extent to the mesh (needs a mesh)",
       "mesh", true, {}, [](Cmd* c) { c->mutable_align_to_mesh(); }, nullptr});
  return ops;
}

// A recipe value as the option's text.
std::string JsonToText(const nlohmann::json& v, const std::string& what, bool flag) {
  if (flag) {
    if (!v.is_boolean()) throw UsageError(what + ": must be true or false");
    return v.get<bool>() ? "true" : "false";
  }
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return v.dump();
  if (v.is_boolean()) throw UsageError(what + ": must be a value, not true or false");
  if (v.is_array()) {
    std::string out;
    for (const nlohmann::json& item : v) {
      if (!out.empty()) out += ",";
      if (item.is_number()) {
        out += item.dump();
      } else if (item.is_array() && item.size() == 2 && item[0].is_number() && item[1].is_number()) {
        out += item[0].dump() + "-" + item[1].dump();
      } else {
        throw UsageError(what + ": list items must be numbers or [a, b] pairs");
      }
    }
    return out;
  }
  throw UsageError(what + ": unsupported value " + v.dump());
}

}  // namespace

const std::vector<OpSpec>& Operations() {
  static const std::vector<OpSpec> kOps = MakeOperations();
  return kOps;
}

const OpSpec* FindOperation(const std::string& name) {
  for (const OpSpec& op : Operations())
    if (op.name == name) return &op;
  return nullptr;
}

std::vector<OptionSpec> OptionSpecs(const OpSpec& op) {
  std::vector<OptionSpec> out;
  for (const OpOption& o : op.options) out.push_back(o.spec);
  return out;
}

v1::Command BuildCommand(const OpSpec& op, const ParsedArgs& args) {
  v1::Command c;
  op.init(&c);
  for (const auto& [name, value] : args.ordered()) {
    auto it = std::find_if(op.options.begin(), op.options.end(),
                           [&](const OpOption& o) { return o.spec.name == name; });
    if (it == op.options.end()) continue;  // a common option of apply/run
    it->set(&c, value);
  }
  if (op.validate) op.validate(args);
  return c;
}

v1::Command BuildCommandFromJson(const nlohmann::json& entry, const std::string& where,
                                 const OpSpec** found) {
  if (!entry.is_object())
    throw UsageError(where + ": must be an object such as {\"op\": \"move\", \"nodes\": [3], ...}");
  auto op_it = entry.find("op");
  if (op_it == entry.end() || !op_it->is_string())
    throw UsageError(where + ": needs \"op\" with an operation name (see apply --help)");
  const OpSpec* op = FindOperation(op_it->get<std::string>());
  if (!op)
    throw UsageError(where + ": unknown operation \"" + op_it->get<std::string>() +
                     "\" (see skeletonlab apply --help)");
  if (found) *found = op;
  ParsedArgs args;  // what was given, for the checks (flags set to false are not)
  std::vector<std::pair<const OpOption*, std::string>> sets;
  for (auto it = entry.begin(); it != entry.end(); ++it) {
    if (it.key() == "op") continue;
    std::string name = it.key();
    std::replace(name.begin(), name.end(), '_', '-');
    auto opt = std::find_if(op->options.begin(), op->options.end(),
                            [&](const OpOption& o) { return o.spec.name == name; });
    if (opt == op->options.end()) {
      std::string names;
      for (const OpOption& o : op->options) names += (names.empty() ? "" : ", ") + o.spec.name;
      throw UsageError(where + " (" + op->name + "): unknown key \"" + it.key() + "\"" +
                       (names.empty() ? std::string(" (it takes none)") : " (it takes " + names + ")"));
    }
    std::string text = JsonToText(*it, where + " (" + op->name + ") \"" + it.key() + "\"",
                                  opt->spec.value.empty());
    sets.emplace_back(&*opt, text);
    if (text != "false" || !opt->spec.value.empty()) args.Add(name, text);
  }
  try {
    v1::Command c;
    op->init(&c);
    for (const auto& [opt, value] : sets) opt->set(&c, value);
    if (op->validate) op->validate(args);
    return c;
  } catch (const UsageError& e) {
    throw UsageError(where + " (" + op->name + "): " + e.what());
  }
}

std::string OperationHelp(const OpSpec& op) {
  std::string out = "usage: skeletonlab apply DOC " + op.name + " [options]\n\n" + op.summary + ".\n";
  if (op.group == "mesh" && op.long_running)
    out += "Runs with progress on stderr; Ctrl-C cancels it and nothing is committed.\n";
  out += "\noptions:\n";
  out += op.options.empty() ? std::string("  (none)\n") : FormatOptions(OptionSpecs(op));
  out +=
      "\ncommon options:\n"
      "  --expect-revision R  refuse (ABORTED) unless the document is at revision R\n"
      "  --dry-run            compute the effect without committing it\n"
      "  --request-id ID      a retry with the same id returns the first result\n"
      "  --merge-key K        consecutive edits with the same key are one undo step\n";
  return out;
}

std::string OperationList() {
  std::string out;
  std::size_t width = 0;
  for (const OpSpec& op : Operations()) width = std::max(width, op.name.size());
  std::string group;
  for (const OpSpec& op : Operations()) {
    if (op.group != group) {
      group = op.group;
      out += group == "node"     ? "\nnode mode:\n"
             : group == "branch" ? "\nbranch mode:\n"
                                 : "\nskeleton-wide (mesh operations need the document's mesh):\n";
    }
    out += "  " + op.name + std::string(width + 2 - op.name.size(), ' ') + op.summary + "\n";
  }
  return out;
}

}  // namespace skeletonlab::cli
