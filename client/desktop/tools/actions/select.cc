// The Select menu: whole selections, every node of one kind, and every node
// of one SWC type or with one tag (the server selects: SetSelectionRequest's
// type and tag).
#include <QComboBox>
#include <QSignalBlocker>
#include <QSpinBox>

#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

ActionHandler SelectKind(v1::NodeKind kind) {
  return [kind](ActionContext& c) {
    v1::SetSelectionRequest req;
    req.set_mode(v1::SetSelectionRequest::REPLACE);
    req.set_kind(kind);
    c.commander()->Select(std::move(req));
  };
}

v1::SetSelectionRequest::Mode ModeOf(const ParameterDialog* d) {
  return d->Bool(QStringLiteral("add")) ? v1::SetSelectionRequest::ADD
                                        : v1::SetSelectionRequest::REPLACE;
}

// The types present (with their counts) or any number.
void SelectByType(ActionContext& c) {
  std::vector<std::uint32_t> types;
  QStringList labels;
  for (const auto& [type, count] : c.mirror().type_counts()) {
    types.push_back(type);
    QString name = QString::fromStdString(TypeName(type));
    name[0] = name[0].toUpper();
    labels << (type < 7 ? QStringLiteral("%1 (%2): %3 nodes").arg(name).arg(type).arg(count)
                        : QStringLiteral("%1: %2 nodes").arg(name).arg(count));
  }
  const int other = int(labels.size());
  labels << QStringLiteral("Another type (the number below)");
  auto* d = c.Form(QStringLiteral("select-type"), QStringLiteral("Select by type"),
                   QStringLiteral("Select every node of one SWC type."));
  // Somas first when there are some: the usual question.
  int first = 0;
  for (std::size_t i = 0; i < types.size(); ++i)
    if (types[i] == kSomaType) first = int(i);
  d->AddChoice(QStringLiteral("type"), QStringLiteral("Type"), labels, first);
  d->AddInt(QStringLiteral("number"), QStringLiteral("Number"),
            types.empty() ? int(kSomaType) : int(types[std::size_t(first)]), 0, 2147483647);
  d->AddBool(QStringLiteral("add"), QStringLiteral("Add to the current selection"), false);
  QComboBox* box = d->ChoiceBox(QStringLiteral("type"));
  QSpinBox* number = d->IntBox(QStringLiteral("number"));
  QObject::connect(box, qOverload<int>(&QComboBox::currentIndexChanged), d, [number, types](int i) {
    if (i < 0 || std::size_t(i) >= types.size()) return;
    QSignalBlocker block(number);
    number->setValue(int(types[std::size_t(i)]));
  });
  QObject::connect(number, qOverload<int>(&QSpinBox::valueChanged), d, [box, types, other](int v) {
    QSignalBlocker block(box);
    auto it = std::find(types.begin(), types.end(), std::uint32_t(v));
    box->setCurrentIndex(it == types.end() ? other : int(it - types.begin()));
  });
  c.Open(d, [&c, d] {
    v1::SetSelectionRequest req;
    req.set_mode(ModeOf(d));
    req.set_type(std::uint32_t(d->Int(QStringLiteral("number"))));
    c.interaction()->SetMode(Interaction::Mode::kNode);
    c.commander()->Select(std::move(req));
  });
}

// The document's tags (with their counts), or any tag typed.
void SelectByTag(ActionContext& c) {
  QStringList tags;
  for (const auto& [tag, count] : c.mirror().tag_counts()) tags << QString::fromStdString(tag);
  auto* d = c.Form(QStringLiteral("select-tag"), QStringLiteral("Select by tag"),
                   tags.isEmpty() ? QStringLiteral("No node of this document has a tag yet.")
                                  : QStringLiteral("Select every node that carries a tag."));
  d->AddText(QStringLiteral("tag"), QStringLiteral("Tag"), tags.isEmpty() ? QString() : tags[0],
             tags);
  d->AddBool(QStringLiteral("add"), QStringLiteral("Add to the current selection"), false);
  c.Open(d, [&c, d] {
    const QString tag = d->Text(QStringLiteral("tag")).trimmed();
    if (tag.isEmpty()) {
      c.Error(QStringLiteral("Select by tag needs a tag."));
      return;
    }
    v1::SetSelectionRequest req;
    req.set_mode(ModeOf(d));
    req.set_tag(tag.toStdString());
    c.interaction()->SetMode(Interaction::Mode::kNode);
    c.commander()->Select(std::move(req));
  });
}

const ActionRegistration kAll{{
    .id = "select.all",
    .label = "Select all",
    .menu = "Select",
    .shortcut = "Ctrl+A",
    .tip = "Select every node (every branch in branch mode)",
    .order = 10,
    .run = [](ActionContext& c) { c.commander()->SelectAll(!c.node_mode()); },
}};
const ActionRegistration kNone{{
    .id = "select.none",
    .label = "Select none",
    .menu = "Select",
    .shortcut = "Esc",
    .tip = "Clear the selection (or leave add-node and pick modes)",
    .order = 20,
    .run = [](ActionContext& c) { c.interaction()->Escape(); },
}};
const ActionRegistration kLeaves{{
    .id = "select.leaves",
    .label = "Select leaves",
    .menu = "Select",
    .tip = "Select every leaf",
    .order = 30,
    .run = SelectKind(v1::NODE_KIND_LEAF),
}};
const ActionRegistration kBranching{{
    .id = "select.branching",
    .label = "Select branching nodes",
    .menu = "Select",
    .tip = "Select every branching node",
    .order = 40,
    .run = SelectKind(v1::NODE_KIND_BRANCHING),
}};
const ActionRegistration kArticulations{{
    .id = "select.articulations",
    .label = "Select articulations",
    .menu = "Select",
    .tip = "Select every articulation",
    .order = 50,
    .run = SelectKind(v1::NODE_KIND_ARTICULATION),
}};
const ActionRegistration kByType{{
    .id = "select.type",
    .label = "Select by type...",
    .menu = "Select",
    .shortcut = "Alt+Y",
    .tip = "Select every node of one SWC type (soma, axon, dendrite... or a number)",
    .order = 60,
    .run = SelectByType,
}};
const ActionRegistration kByTag{{
    .id = "select.tag",
    .label = "Select by tag...",
    .menu = "Select",
    .shortcut = "Alt+K",
    .tip = "Select every node that carries a tag",
    .order = 70,
    .run = SelectByTag,
}};

}  // namespace
}  // namespace skeletonlab::desktop
