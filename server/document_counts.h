// The counts a listing shows, between the API's v1::Document and the stored
// DocumentCounts (store/store.h): the server computes them once per revision
// into a v1::Document, writes them with the document's row, and a listing of
// a document that is not in memory reads them back from the row.
#pragma once

#include "skeletonlab/v1/documents.pb.h"
#include "store/store.h"

namespace skeletonlab::server {

// The counts of `d` besides its nodes (links, components, loops, branches,
// kinds).
inline DocumentCounts CountsFromProto(const ::skeletonlab::v1::Document& d) {
  DocumentCounts c;
  c.links = d.links();
  c.components = d.components();
  c.loops = d.loops();
  c.branches = d.branches();
  c.leaf = d.kinds().leaf();
  c.joint = d.kinds().joint();
  c.branching = d.kinds().branching();
  c.articulation = d.kinds().articulation();
  c.isolated = d.kinds().isolated();
  return c;
}

// Sets those fields of `d` (its nodes stay).
inline void CountsToProto(const DocumentCounts& c, ::skeletonlab::v1::Document* d) {
  d->set_links(c.links);
  d->set_components(c.components);
  d->set_loops(c.loops);
  d->set_branches(c.branches);
  ::skeletonlab::v1::KindCounts* k = d->mutable_kinds();
  k->set_leaf(c.leaf);
  k->set_joint(c.joint);
  k->set_branching(c.branching);
  k->set_articulation(c.articulation);
  k->set_isolated(c.isolated);
}

}  // namespace skeletonlab::server
