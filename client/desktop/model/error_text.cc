#include "client/desktop/model/error_text.h"

#include <QStringList>
#include <map>
#include <string>

namespace skeletonlab::desktop {

namespace {

QString NodeList(const std::vector<std::uint64_t>& nodes) {
  QStringList parts;
  std::size_t shown = std::min<std::size_t>(nodes.size(), 12);
  for (std::size_t i = 0; i < shown; ++i) parts << QString::number(nodes[i]);
  QString s = parts.join(QStringLiteral(", "));
  if (nodes.size() > shown) s += QStringLiteral(" and %1 more").arg(nodes.size() - shown);
  return s;
}

// The sentence for a reason token, or an empty string.
QString Sentence(const std::string& reason) {
  static const std::map<std::string, const char*> kText = {
      {"WOULD_SPLIT", "it would split the skeleton into separate parts"},
      {"NOT_A_JOINT", "it needs a joint: a node with exactly two links"},
      {"NOT_A_NEIGHBOR", "the node chosen to receive the links is not a neighbour"},
      {"NOT_LINKED", "the two nodes are not linked"},
      {"ALREADY_LINKED", "the two nodes are linked already"},
      {"SELF_LINK", "a node cannot be linked to itself"},
      {"SAME_NODE", "it needs two different nodes"},
      {"UNKNOWN_NODE", "a node it names no longer exists (someone may have removed it)"},
      {"UNKNOWN_BRANCH", "the branch no longer exists"},
      {"NO_BRANCH", "there is no branch there"},
      {"UNKNOWN_DOCUMENT", "the document does not exist (any more)"},
      {"UNKNOWN_MESH", "the mesh does not exist on the server"},
      {"UNKNOWN_COMMENT", "the comment no longer exists"},
      {"NO_MESH", "the document has no mesh attached"},
      {"MESH_NOT_CLOSED", "the mesh is not closed, so inside and outside are undefined"},
      {"MESH_NOT_MANIFOLD", "the mesh is not manifold"},
      {"WOULD_LEAVE_MESH", "a node would leave the mesh (keep inside is on)"},
      {"CANNOT_MOVE_INSIDE", "a node could not be moved inside the mesh"},
      {"NOT_LEAF_ENDING", "it needs a leaf-ending branch"},
      {"NOT_ARTICULATION_OR_LEAF", "posing needs an articulation or a leaf"},
      {"NO_BRANCHING_END", "the branch has no branching end to pivot about"},
      {"RING", "the branch is a ring (a closed loop of joints) and has no end"},
      {"WHOLE_COMPONENT",
       "the branch is a whole component (a chain between two leaves); remove its nodes in node "
       "mode instead"},
      {"EMPTY_CLIPBOARD", "your clipboard is empty: copy some nodes first"},
      {"CLIPBOARD_EMPTY", "your clipboard is empty: copy some nodes first"},
      {"SOURCE_NOT_COPIED", "the source node must be one of the copied nodes"},
      {"NOT_CONNECTED", "the copied nodes must form one connected piece"},
      {"NOT_EMPTY", "a node without an anchor can only be added to an empty document"},
      {"NOTHING_TO_UNDO", "there is nothing of yours to undo in this document"},
      {"NOTHING_TO_REDO", "there is nothing of yours to redo"},
      {"UNDO_CONFLICT", "someone changed what your last step touched since"},
      {"REDO_CONFLICT", "someone changed what your undo touched since"},
      {"STALE", "the document changed in the meantime; try again"},
      {"STALE_REVISION", "the document changed in the meantime; try again"},
      {"BAD_COUNT", "the node count is too small for the branch (its ends and articulations stay)"},
      {"NEGATIVE_RADIUS", "a radius would become negative"},
      {"NON_FINITE", "a number is not finite"},
      {"NON_FINITE_RESULT", "the result would not be a finite number"},
      {"ZERO_AXIS", "the rotation axis must not be zero"},
      {"ZERO_QUATERNION", "the rotation must not be zero"},
      {"TOO_MANY_NODES", "the document would exceed the server's node limit"},
      {"TOO_MANY_FACES", "the mesh exceeds the server's face limit"},
      {"TOO_MANY_LONG_CALLS", "you already run as many long operations as the server allows"},
      {"EMPTY_SKELETON", "the document has no nodes"},
      {"EMPTY_MESH", "the mesh has no faces"},
      {"EMPTY_TEXT", "a comment needs some text"},
      {"ARTICULATIONS", "articulations can only be set on joints"},
      {"UNKNOWN_FORMAT", "the file's format was not recognised"},
      {"PARSE_ERROR", "the file could not be read"},
      {"TRUNCATED", "the file ends too early"},
      {"COUNT_MISMATCH", "the file's counts do not match its content"},
      {"ROLE", "your role on this document does not allow it"},
      {"NODE_LOCKED", "a node it would move, resize or remove is locked"},
      {"NOT_STORED", "the server could not store the edit"},
      {"SHUTTING_DOWN", "the server is shutting down"},
      {"NOT_AUTHOR", "only a comment's author can edit it"},
      {"HAS_REPLIES", "the comment has replies: delete them first"},
      {"BAD_TAG",
       "a tag must be 1 to 64 bytes of text, without control characters or a leading or "
       "trailing space"},
      {"TOO_MANY_TAGS", "a node can carry at most 32 tags"},
      {"NODE_PROTECTED",
       "a node it would remove or move is of a protected type (somas, unless the operation's "
       "protected types say otherwise)"},
  };
  auto it = kText.find(reason);
  return it == kText.end() ? QString() : QString::fromUtf8(it->second);
}

QString CodeSentence(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::UNAVAILABLE:
      return QStringLiteral("the server cannot be reached");
    case grpc::StatusCode::UNAUTHENTICATED:
      return QStringLiteral("the server did not accept your token");
    case grpc::StatusCode::PERMISSION_DENIED:
      return QStringLiteral("you are not allowed to do this on this document");
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return QStringLiteral("the server did not answer in time");
    case grpc::StatusCode::CANCELLED:
      return QStringLiteral("it was cancelled");
    case grpc::StatusCode::ABORTED:
      return QStringLiteral("the document changed in the meantime; try again");
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return QStringLiteral("a server limit was reached");
    case grpc::StatusCode::INTERNAL:
      return QStringLiteral("the server hit an internal error (it has logged it)");
    default:
      return QString();
  }
}

// What the desktop adds to a refusal: where in its own menus the way out is.
// The server's message says what happened; this only says where to click.
QString DesktopHint(const std::string& reason) {
  static const std::map<std::string, const char*> kHint = {
      {"NODE_LOCKED", "Unlock first: Node > Unlock (Alt+L)."},
      {"NO_MESH", "Attach a mesh first: File > Attach mesh."},
      {"CLIPBOARD_EMPTY", "Copy some nodes first."},
      {"NOT_STORED", "Nothing changed; try again later."},
  };
  auto it = kHint.find(reason);
  return it == kHint.end() ? QString() : QString::fromUtf8(it->second);
}

}  // namespace

// One sentence says what happened, once: the server's own message when the
// refusal has a reason (it names the nodes and the way out), else this
// client's sentence for the reason or the code, with the transport's message
// in parentheses. Then the desktop's hint, the conflicts when the message does
// not name them, the line of a file, and the code and reason.
QString ReadableError(const client::Error& error, const QString& action) {
  QString server_message = QString::fromStdString(error.message);
  if (error.code == grpc::StatusCode::CANCELLED)
    return QStringLiteral("%1 was cancelled. [CANCELLED]").arg(action);
  QString text;
  bool message_names_nodes = false;
  if (!error.reason.empty() && !server_message.isEmpty()) {
    text = QStringLiteral("%1 was refused: %2").arg(action, server_message);
    message_names_nodes = true;
  } else {
    QString why = Sentence(error.reason);
    if (why.isEmpty()) why = CodeSentence(error.code);
    if (why.isEmpty()) {
      text = QStringLiteral("%1 failed: %2").arg(action, server_message);
    } else {
      text = QStringLiteral("%1 was refused: %2").arg(action, why);
      if (!server_message.isEmpty()) text += QStringLiteral(" (%1)").arg(server_message);
    }
  }
  if (!text.endsWith(QLatin1Char('.'))) text += QLatin1Char('.');
  QString hint = DesktopHint(error.reason);
  if (!hint.isEmpty()) text += QLatin1Char(' ') + hint;
  if (!error.conflicts.empty() && !server_message.contains(QStringLiteral(" was changed by "))) {
    QStringList who;
    for (const client::NodeConflictInfo& c : error.conflicts)
      who << QStringLiteral("node %1 was changed by %2 at revision %3")
                 .arg(c.node)
                 .arg(QString::fromStdString(c.user))
                 .arg(c.revision);
    text += QStringLiteral(" Since then: %1.").arg(who.join(QStringLiteral("; ")));
  } else if (!error.nodes.empty() && !message_names_nodes) {
    text += QStringLiteral(" Nodes concerned: %1.").arg(NodeList(error.nodes));
  }
  if (error.line > 0) text += QStringLiteral(" Line %1.").arg(error.line);
  text += QStringLiteral(" [%1%2]").arg(
      QString::fromUtf8(client::CodeName(error.code)),
      error.reason.empty() ? QString()
                           : QStringLiteral(" ") + QString::fromStdString(error.reason));
  return text;
}

QString Counted(qulonglong n, const char* one, const char* many) {
  return QStringLiteral("%1 %2").arg(n).arg(QString::fromUtf8(n == 1 ? one : many));
}

}  // namespace skeletonlab::desktop
