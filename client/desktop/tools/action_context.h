// ActionContext: what an action's handler (tools/actions/) works with: the
// window's session, document, commander and view, the selection, and the
// usual steps of a handler: check the selection, ask a dialog, send the
// commands. Nothing is edited locally: the result arrives through the change
// feed.
//
//   void Run(ActionContext& c) {
//     if (!c.NeedNodes(2, 2, QStringLiteral("Midpoint"))) return;
//     auto n = c.SelectedNodes();
//     v1::Command cmd;
//     ...
//     c.Send({cmd}, QStringLiteral("Midpoint"));
//   }
//
// Thread-safety: interface thread only.
#pragma once

#include <QString>
#include <QVector3D>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "client/desktop/model/document_mirror.h"
#include "skeletonlab/v1/operations.pb.h"

class QAction;
class QDialog;

namespace skeletonlab::desktop {

namespace v1 = ::skeletonlab::v1;

class Commander;
class DocumentModel;
class Interaction;
class MainWindow;
class ParameterDialog;
class Session;
class Viewport;

class ActionContext {
 public:
  explicit ActionContext(MainWindow* window) : window_(window) {}

  MainWindow* window() const { return window_; }  // the parent of dialogs
  Session* session() const;
  DocumentModel* model() const;
  const DocumentMirror& mirror() const;
  Commander* commander() const;
  Viewport* viewport() const;
  Interaction* interaction() const;
  QAction* action(const QString& id) const;
  bool node_mode() const;
  bool has_document() const;

  // The selection: nodes sorted by id.
  std::vector<std::uint64_t> SelectedNodes() const;
  std::vector<LinkPair> SelectedBranches() const;
  // True when min..max nodes (at least one branch) are selected; otherwise
  // says what `what` needs.
  bool NeedNodes(std::size_t min, std::size_t max, const QString& what);
  bool NeedBranches(const QString& what);
  QVector3D Centroid(const std::vector<std::uint64_t>& nodes) const;

  // Sends a batch as one revision; long ones through the progress stream
  // (a job with Cancel).
  void Send(std::vector<v1::Command> commands, const QString& label, bool long_running = false);
  void Error(const QString& text, const std::vector<std::uint64_t>& nodes = {});
  void Info(const QString& text);

  // A parameter form named "dialog.<name>" (tests find it by that name).
  ParameterDialog* Form(const QString& name, const QString& title, const QString& explanation);
  // Opens `dialog` window-modal (the window stays live), deleted when closed;
  // `accepted` runs when the user applies it.
  void Open(QDialog* dialog, std::function<void()> accepted = {});

 private:
  MainWindow* window_;
};

// The "selected branches or every branch" choice of the branch operations;
// index 0 is the selection when there is one.
void AddBranchScope(ParameterDialog* d, std::size_t selected);
bool AllBranches(const ParameterDialog* d, std::size_t selected);

// What the automatic operations keep as it is (their `protect_types`), one
// control for every such dialog: "Keep somas (default)", "Keep only locked
// nodes", or "Keep these types:" with a comma-separated list of numbers or
// names (checked on Apply). Locked nodes are kept in every case.
//
//   AddProtection(d);
//   ...
//   SetProtection(d, op);  // in the accepted callback
void AddProtection(ParameterDialog* d);
// The chosen set: nullopt for the default (the field left unset), an empty
// set for locked nodes only.
std::optional<v1::TypeSet> Protection(const ParameterDialog* d);
template <typename Op>
void SetProtection(const ParameterDialog* d, Op* op) {
  if (auto set = Protection(d)) *op->mutable_protect_types() = *set;
}

}  // namespace skeletonlab::desktop
