#include "client/desktop/model/document_model.h"

#include <QDateTime>
#include <algorithm>
#include <cmath>
#include <functional>

#include "client/desktop/model/error_text.h"
#include "client/desktop/model/review_marks.h"

namespace skeletonlab::desktop {

std::shared_ptr<MeshGeometry> BuildMeshGeometry(client::MeshData data) {
  auto g = std::make_shared<MeshGeometry>();
  g->id = data.mesh.id();
  g->name = data.mesh.name();
  g->closed = data.mesh.closed();
  g->positions = std::move(data.vertices);
  g->faces = std::move(data.faces);
  const std::size_t nv = g->positions.size() / 3;
  // Faces that name a vertex that does not exist are dropped (a download
  // never has them; a defensive check costs one pass).
  std::size_t kept = 0;
  for (std::size_t f = 0; f + 2 < g->faces.size(); f += 3) {
    if (g->faces[f] < nv && g->faces[f + 1] < nv && g->faces[f + 2] < nv) {
      for (int k = 0; k < 3; ++k) g->faces[kept + k] = g->faces[f + k];
      kept += 3;
    }
  }
  g->faces.resize(kept);
  g->normals.assign(g->positions.size(), 0.0f);
  const float* p = g->positions.data();
  for (std::size_t f = 0; f < g->faces.size(); f += 3) {
    std::uint32_t a = g->faces[f], b = g->faces[f + 1], c = g->faces[f + 2];
    float ux = p[3 * b] - p[3 * a], uy = p[3 * b + 1] - p[3 * a + 1],
          uz = p[3 * b + 2] - p[3 * a + 2];
    float vx = p[3 * c] - p[3 * a], vy = p[3 * c + 1] - p[3 * a + 1],
          vz = p[3 * c + 2] - p[3 * a + 2];
    // The cross product's length is twice the area: area-weighted normals.
    float nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    for (std::uint32_t v : {a, b, c}) {
      g->normals[3 * v] += nx;
      g->normals[3 * v + 1] += ny;
      g->normals[3 * v + 2] += nz;
    }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    float* n = &g->normals[3 * v];
    float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len > 0) {
      n[0] /= len;
      n[1] /= len;
      n[2] /= len;
    } else {
      n[2] = 1;
    }
  }
  std::vector<std::uint64_t> keys;
  keys.reserve(g->faces.size());
  for (std::size_t f = 0; f < g->faces.size(); f += 3) {
    for (int k = 0; k < 3; ++k) {
      std::uint64_t a = g->faces[f + k], b = g->faces[f + (k + 1) % 3];
      if (a > b) std::swap(a, b);
      keys.push_back(a << 32 | b);
    }
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  g->edges.reserve(keys.size() * 2);
  for (std::uint64_t k : keys) {
    g->edges.push_back(static_cast<std::uint32_t>(k >> 32));
    g->edges.push_back(static_cast<std::uint32_t>(k & 0xffffffffu));
  }
  if (nv > 0) {
    g->lo = {p[0], p[1], p[2]};
    g->hi = g->lo;
    for (std::size_t v = 0; v < nv; ++v)
      for (int k = 0; k < 3; ++k) {
        g->lo[k] = std::min<double>(g->lo[k], p[3 * v + k]);
        g->hi[k] = std::max<double>(g->hi[k], p[3 * v + k]);
      }
  }
  return g;
}

DocumentModel::DocumentModel(Session* session, QObject* parent)
    : QObject(parent), session_(session) {
  review_ = new ReviewTracker(session_, this);
}

QColor DocumentModel::UserColor(const std::string& user) const {
  for (const client::PresenceInfo& p : presence_)
    if (p.user == user) {
      QColor c(QString::fromStdString(p.color));
      if (c.isValid()) return c;
    }
  auto it = colors_.find(user);
  if (it != colors_.end()) return it->second;
  // The server's palette and choice (a stable colour per user name).
  static const char* kPalette[] = {"#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4",
                                   "#42d4f4", "#f032e6", "#bfef45", "#469990", "#9a6324"};
  return QColor(QString::fromLatin1(
      kPalette[std::hash<std::string>{}(user) % (sizeof kPalette / sizeof *kPalette)]));
}

DocumentModel::~DocumentModel() { Close(); }

void DocumentModel::Open(const QString& document) {
  Close();
  document_ = document;
  wake_pending_ = std::make_shared<std::atomic<bool>>(false);
  client::Replica::Options o;
  o.queue_events = true;
  // The callback runs on the replica's thread: it only posts one wake-up until
  // the interface thread has drained the queue.
  std::shared_ptr<std::atomic<bool>> pending = wake_pending_;
  QPointer<DocumentModel> self(this);
  o.on_event = [pending, self](const client::ReplicaEvent&) {
    if (pending->exchange(true)) return;
    QMetaObject::invokeMethod(
        self.data(),
        [self] {
          if (self) self->Drain();
        },
        Qt::QueuedConnection);
  };
  replica_ = std::make_unique<client::Replica>(session_->connection(), document.toStdString(), o);
  replica_->Start();
}

void DocumentModel::Close() {
  if (replica_) {
    replica_->Stop();
    replica_.reset();
  }
  document_.clear();
  mirror_ = DocumentMirror();
  selection_ = {};
  presence_.clear();
  others_.clear();
  comments_.clear();
  mesh_.reset();
  mesh_loading_.clear();
  connected_ = false;
  if (review_) review_->Clear();
}

void DocumentModel::Drain() {
  if (!replica_) return;
  wake_pending_->store(false);
  std::vector<client::ReplicaEvent> events = replica_->PollEvents();
  bool reread = false;
  for (const client::ReplicaEvent& e : events) {
    switch (e.kind) {
      case client::ReplicaEvent::Kind::kSnapshot:
        reread = true;
        break;
      case client::ReplicaEvent::Kind::kChange: {
        if (reread) break;  // the snapshot read below contains it
        if (!mirror_.Apply(e)) break;
        if (mirror_.inconsistent()) {
          reread = true;
          break;
        }
        ChangeInfo info;
        info.revision = e.revision;
        info.author = QString::fromStdString(e.author);
        info.op = QString::fromStdString(e.op);
        info.time_ms = e.time_ms;
        info.added = e.added_nodes.size();
        info.removed = e.removed_nodes.size();
        info.changed = e.changed_nodes.size();
        for (const auto& [id, n] : e.added_nodes) info.changed_ids.push_back(id);
        for (const auto& [id, n] : e.changed_nodes) info.changed_ids.push_back(id);
        last_latency_ms_ = QDateTime::currentMSecsSinceEpoch() - e.time_ms;
        bool pruned = PruneSelection(e.removed_nodes, e.removed_links);
        emit changed(info);
        if (pruned) emit selectionChanged();
        break;
      }
      case client::ReplicaEvent::Kind::kPresence:
        if (!reread) ApplyPresence(e.presence);
        break;
      case client::ReplicaEvent::Kind::kComment:
        if (reread) break;
        if (e.comment_kind == "DELETED")
          comments_.erase(e.comment.id);
        else
          comments_[e.comment.id] = e.comment;
        emit commentsChanged();
        break;
      case client::ReplicaEvent::Kind::kReview:
        if (!reread) emit reviewsChanged();
        break;
      case client::ReplicaEvent::Kind::kConnection:
        connected_ = e.connected;
        if (!e.connected && replica_->error()) {
          emit failed(ReadableError(*replica_->error(), QStringLiteral("Following the document")));
        }
        emit connectionChanged(e.connected, QString::fromStdString(e.message));
        break;
    }
  }
  if (reread) ApplySnapshot();
}

void DocumentModel::ApplySnapshot() {
  std::vector<client::PresenceInfo> presence;
  std::map<std::string, client::CommentInfo> comments;
  replica_->Read([&](const client::ReplicaData& d) {
    mirror_.Reset(d);
    presence = d.presence;
    comments = d.comments;
  });
  if (!mirror_.has_snapshot()) return;
  comments_ = std::move(comments);
  emit reset();
  ApplyPresence(presence);
  emit commentsChanged();
  if (!mirror_.mesh().empty() && (!mesh_ || mesh_->id != mirror_.mesh()) &&
      mesh_loading_ != mirror_.mesh()) {
    ReloadMesh(mirror_.mesh());
  } else if (mirror_.mesh().empty() && mesh_) {
    mesh_.reset();
    emit meshChanged();
  }
}

void DocumentModel::ReloadMesh(const std::string& mesh_id) {
  mirror_.set_mesh(mesh_id);
  if (mesh_id.empty()) {
    mesh_.reset();
    emit meshChanged();
    return;
  }
  mesh_loading_ = mesh_id;
  v1::GetMeshRequest req;
  req.set_mesh(mesh_id);
  session_->Read<std::shared_ptr<MeshGeometry>>(
      [req](client::Client& c) -> client::Result<std::shared_ptr<MeshGeometry>> {
        auto r = c.DownloadMesh(req);
        if (!r.ok()) return r.error();
        return BuildMeshGeometry(std::move(*r));
      },
      this,
      [this, mesh_id](client::Result<std::shared_ptr<MeshGeometry>> r) {
        if (mesh_loading_ == mesh_id) mesh_loading_.clear();
        if (!r.ok()) {
          emit failed(ReadableError(r.error(), QStringLiteral("Loading the mesh")));
          return;
        }
        if (mirror_.mesh() != mesh_id) return;  // replaced meanwhile
        mesh_ = *r;
        emit meshChanged();
      });
}

void DocumentModel::SetOwnSelection(const v1::Selection& selection) {
  SelectionSet s;
  for (std::uint64_t id : selection.nodes()) s.nodes.insert(id);
  for (const v1::Link& l : selection.branches()) s.branches.push_back({l.a(), l.b()});
  if (!selection.user().empty()) session_->set_user(QString::fromStdString(selection.user()));
  selection_ = std::move(s);
  emit selectionChanged();
}

void DocumentModel::ApplyPresence(const std::vector<client::PresenceInfo>& presence) {
  presence_ = presence;
  for (const client::PresenceInfo& p : presence_) {
    QColor c(QString::fromStdString(p.color));
    if (c.isValid()) colors_[p.user] = c;
  }
  others_.clear();
  const std::string me = session_->user().toStdString();
  for (const client::PresenceInfo& p : presence_) {
    if (!me.empty() && p.user == me) {
      if (pending_selection_ == 0) {
        SelectionSet s;
        s.nodes.insert(p.selected_nodes.begin(), p.selected_nodes.end());
        s.branches = p.selected_branches;
        bool same = s.nodes == selection_.nodes && s.branches == selection_.branches;
        if (!same) {
          selection_ = std::move(s);
          emit selectionChanged();
        }
      }
      continue;
    }
    others_.push_back(p);
  }
  emit presenceChanged();
}

bool DocumentModel::PruneSelection(const std::vector<std::uint64_t>& removed_nodes,
                                   const std::vector<LinkPair>& removed_links) {
  // Deleted nodes leave selections (the server does the same; this keeps the
  // view right until its presence event arrives). Ids the mirror does not know
  // yet (a node just added and selected) stay.
  bool pruned = false;
  for (std::uint64_t id : removed_nodes) pruned |= selection_.nodes.erase(id) > 0;
  if (!removed_links.empty() && !selection_.branches.empty()) {
    std::size_t before = selection_.branches.size();
    selection_.branches.erase(
        std::remove_if(selection_.branches.begin(), selection_.branches.end(),
                       [&](const LinkPair& l) { return !mirror_.Linked(l.first, l.second); }),
        selection_.branches.end());
    pruned |= selection_.branches.size() != before;
  }
  return pruned;
}

}  // namespace skeletonlab::desktop
