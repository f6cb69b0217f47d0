// The action of an operation that has no action file of its own, made from
// the descriptor alone: its name as the label, its group's menu and mode, its
// summary as the tooltip, and a handler that fills the operation's message
// from the selection and a form of its other fields:
//
//   uint64 (repeated)   the selected nodes      Link (repeated)   the selected branches
//   uint64              the next selected node  Link              each selected branch
//   bool                a check box             enum              its named values
//   numbers             a field (with "default" when the field is optional)
//   string              a line of text
//   Vec3                three fields            Rotation          an axis and an angle
//
// Fields are labelled by their comments. An action file replaces this with
// the operation's own gestures and dialog.
#include <google/protobuf/reflection.h>

#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

namespace pb = ::google::protobuf;
using FD = pb::FieldDescriptor;

QString Label(const FD* f) {
  QString s = QString::fromStdString(v1::CommentOf(f));
  if (s.isEmpty()) s = QString::fromStdString(f->name()).replace(QLatin1Char('_'), QLatin1Char(' '));
  s[0] = s[0].toUpper();
  return s;
}

QString Key(const FD* f) { return QString::fromStdString(f->name()); }

bool IsNode(const FD* f) { return f->cpp_type() == FD::CPPTYPE_UINT64; }
bool IsLink(const FD* f) { return f->message_type() == v1::Link::descriptor(); }
bool IsVec(const FD* f) { return f->message_type() == v1::Vec3::descriptor(); }
bool IsRotation(const FD* f) { return f->message_type() == v1::Rotation::descriptor(); }
// Set only when the user says so: proto3 `optional`, a oneof member, a
// message.
bool Optional(const FD* f) { return f->has_presence() && !v1::ParamOf(f).required(); }

// The fields the form asks for (the selection gives the others).
bool InForm(const FD* f) {
  if (f->is_repeated() || IsNode(f) || IsLink(f)) return false;
  return f->cpp_type() != FD::CPPTYPE_MESSAGE || IsVec(f) || IsRotation(f);
}

void AddField(ParameterDialog* d, const FD* f) {
  const QString key = Key(f), label = Label(f);
  switch (f->cpp_type()) {
    case FD::CPPTYPE_BOOL:
      d->AddBool(key, label, v1::ParamOf(f).default_true());
      break;
    case FD::CPPTYPE_ENUM:
      d->AddEnum(key, label, f->enum_type());
      break;
    case FD::CPPTYPE_STRING:
      d->AddText(key, label, QString(), {}, QString::fromStdString(v1::ParamOf(f).placeholder()));
      break;
    case FD::CPPTYPE_DOUBLE:
    case FD::CPPTYPE_FLOAT:
      if (Optional(f))
        d->AddOptionalDouble(key, label, 1, -1e9, 1e9, QStringLiteral("default"), 5);
      else
        d->AddDouble(key, label, 0, -1e9, 1e9, 5);
      break;
    case FD::CPPTYPE_INT32:
    case FD::CPPTYPE_UINT32:
    case FD::CPPTYPE_INT64:
      if (Optional(f))
        d->AddOptionalInt(key, label, 1, 0, 1'000'000'000, QStringLiteral("default"));
      else
        d->AddInt(key, label, 0, 0, 1'000'000'000);
      break;
    case FD::CPPTYPE_MESSAGE:
      if (IsRotation(f)) {
        d->AddVector(key + QStringLiteral(".axis"), label + QStringLiteral(": axis"),
                     QVector3D(0, 0, 1));
        d->AddDouble(key + QStringLiteral(".angle"), label + QStringLiteral(": angle (degrees)"), 0,
                     -3600, 3600, 3);
      } else {
        if (Optional(f)) d->AddBool(key + QStringLiteral(".set"), QStringLiteral("Set: ") + label, false);
        d->AddVector(key, label, QVector3D());
      }
      break;
    default:
      break;
  }
}

void ReadField(const ParameterDialog* d, const FD* f, pb::Message* m) {
  const pb::Reflection* r = m->GetReflection();
  const QString key = Key(f);
  switch (f->cpp_type()) {
    case FD::CPPTYPE_BOOL:
      r->SetBool(m, f, d->Bool(key));
      break;
    case FD::CPPTYPE_ENUM:
      r->SetEnumValue(m, f, d->EnumValue(key));
      break;
    case FD::CPPTYPE_STRING: {
      QString text = d->Text(key).trimmed();
      if (!text.isEmpty() || v1::ParamOf(f).required()) r->SetString(m, f, text.toStdString());
      break;
    }
    case FD::CPPTYPE_DOUBLE:
    case FD::CPPTYPE_FLOAT: {
      std::optional<double> v = Optional(f) ? d->OptionalDouble(key) : d->Double(key);
      if (!v) break;
      if (f->cpp_type() == FD::CPPTYPE_DOUBLE)
        r->SetDouble(m, f, *v);
      else
        r->SetFloat(m, f, float(*v));
      break;
    }
    case FD::CPPTYPE_INT32:
    case FD::CPPTYPE_UINT32:
    case FD::CPPTYPE_INT64: {
      std::optional<int> v = Optional(f) ? d->OptionalInt(key) : d->Int(key);
      if (!v) break;
      if (f->cpp_type() == FD::CPPTYPE_INT32) r->SetInt32(m, f, *v);
      if (f->cpp_type() == FD::CPPTYPE_UINT32) r->SetUInt32(m, f, std::uint32_t(*v));
      if (f->cpp_type() == FD::CPPTYPE_INT64) r->SetInt64(m, f, *v);
      break;
    }
    case FD::CPPTYPE_MESSAGE:
      if (IsRotation(f)) {
        double angle = d->Double(key + QStringLiteral(".angle"));
        if (angle != 0 || v1::ParamOf(f).required())
          r->MutableMessage(m, f)->CopyFrom(AxisAngle(d->Vector(key + QStringLiteral(".axis")), angle));
      } else if (!Optional(f) || d->Bool(key + QStringLiteral(".set"))) {
        r->MutableMessage(m, f)->CopyFrom(Vec(d->Vector(key)));
      }
      break;
    default:
      break;
  }
}

// The commands: the selection in the node and link fields, the form in the
// others; one command per selected branch for an operation on one branch.
// Empty with a message shown when the selection does not fit.
std::vector<v1::Command> Commands(ActionContext& c, const v1::Operation& op,
                                  const ParameterDialog* d, const QString& what) {
  const pb::Descriptor* m = op.message;
  std::vector<std::uint64_t> nodes = c.SelectedNodes();
  std::vector<LinkPair> branches = c.SelectedBranches();
  bool per_branch = false;
  for (int i = 0; i < m->field_count(); ++i)
    if (IsLink(m->field(i)) && !m->field(i)->is_repeated()) per_branch = true;
  if (per_branch && branches.empty()) {
    c.NeedBranches(what);
    return {};
  }
  std::vector<v1::Command> out;
  for (std::size_t b = 0; b < (per_branch ? branches.size() : 1); ++b) {
    v1::Command cmd;
    pb::Message* msg = op.Select(&cmd);
    const pb::Reflection* r = msg->GetReflection();
    std::size_t next_node = 0;
    for (int i = 0; i < m->field_count(); ++i) {
      const FD* f = m->field(i);
      const bool required = v1::ParamOf(f).required();
      if (IsNode(f) && f->is_repeated()) {
        for (std::uint64_t n : nodes) r->AddUInt64(msg, f, n);
        if (required && nodes.empty()) {
          c.NeedNodes(1, SIZE_MAX, what);
          return {};
        }
      } else if (IsNode(f)) {
        if (next_node < nodes.size())
          r->SetUInt64(msg, f, nodes[next_node++]);
        else if (required) {
          c.NeedNodes(next_node + 1, SIZE_MAX, what);
          return {};
        }
      } else if (IsLink(f) && f->is_repeated()) {
        for (const LinkPair& l : branches) r->AddMessage(msg, f)->CopyFrom(ToLink(l));
      } else if (IsLink(f)) {
        if (branches.empty()) {
          c.NeedBranches(what);
          return {};
        }
        r->MutableMessage(msg, f)->CopyFrom(ToLink(branches[b]));
      } else if (d && InForm(f)) {
        ReadField(d, f, msg);
      }
    }
    out.push_back(std::move(cmd));
  }
  return out;
}

}  // namespace

ActionSpec GenericAction(const v1::Operation& op) {
  bool form = false;
  for (int i = 0; i < op.message->field_count(); ++i) form |= InForm(op.message->field(i));
  ActionSpec spec;
  spec.id = QString::fromStdString(op.name());
  QString name = QString::fromStdString(op.name()).replace(QLatin1Char('-'), QLatin1Char(' '));
  name[0] = name[0].toUpper();
  spec.label = form ? name + QStringLiteral("...") : name;
  spec.operation = &op;  // the catalogue adds the menu, the mode and the tooltip
  const v1::Operation* o = &op;
  spec.run = [o, form, name](ActionContext& c) {
    if (!form) {
      std::vector<v1::Command> cmds = Commands(c, *o, nullptr, name);
      if (!cmds.empty()) c.Send(std::move(cmds), name, o->info.long_running());
      return;
    }
    auto* d = c.Form(QString::fromStdString(o->name()), name,
                     QString::fromStdString(o->description));
    for (int i = 0; i < o->message->field_count(); ++i)
      if (InForm(o->message->field(i))) AddField(d, o->message->field(i));
    c.Open(d, [&c, d, o, name] {
      std::vector<v1::Command> cmds = Commands(c, *o, d, name);
      if (!cmds.empty()) c.Send(std::move(cmds), name, o->info.long_running());
    });
  };
  return spec;
}

}  // namespace skeletonlab::desktop
