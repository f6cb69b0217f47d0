// set-type: the SWC type of the selected nodes (Node.type), chosen among the
// standard names (the API's NodeType: undefined, soma, axon, basal and apical
// dendrite, fork and end point) or as a number (7 and up: custom). The choice
// and the number follow each other; the number is what is sent.
#include <QComboBox>
#include <QSignalBlocker>
#include <QSpinBox>

#include "client/desktop/tools/actions/action.h"
#include "skeletonlab/v1/types.pb.h"

namespace skeletonlab::desktop {
namespace {

// "Soma (1)", ...; the last entry stands for any other number.
QStringList TypeChoices(int* custom_index) {
  QStringList out;
  const auto* e = v1::NodeType_descriptor();
  for (int i = 0; i < e->value_count(); ++i) {
    QString name = QString::fromStdString(v1::ValueName(e->value(i), ' '));
    name[0] = name[0].toUpper();
    out << QStringLiteral("%1 (%2)").arg(name).arg(e->value(i)->number());
  }
  *custom_index = int(out.size());
  out << QStringLiteral("Custom (the number below)");
  return out;
}

// The choice's index of a type number: its standard name, else custom.
int ChoiceOf(int type, int custom_index) {
  const auto* e = v1::NodeType_descriptor();
  for (int i = 0; i < e->value_count(); ++i)
    if (e->value(i)->number() == type) return i;
  return custom_index;
}

void Run(ActionContext& c) {
  if (!c.NeedNodes(1, SIZE_MAX, QStringLiteral("Set type"))) return;
  auto n = c.SelectedNodes();
  // The selection's type when they all have one, else soma (the usual first
  // annotation of an imported tree).
  std::uint32_t current = c.mirror().Type(n.front());
  for (std::uint64_t id : n)
    if (c.mirror().Type(id) != current) current = kSomaType;
  auto* d =
      c.Form(QStringLiteral("set-type"), QStringLiteral("Set type of %1").arg(Counted(n.size(), "node", "nodes")),
             QStringLiteral("The SWC structure type: a standard one by name, or any number "
                            "(7 and up are custom). Locked nodes can be typed too."));
  int custom = 0;
  QStringList choices = TypeChoices(&custom);
  d->AddChoice(QStringLiteral("name"), QStringLiteral("Type"), choices,
               ChoiceOf(int(current), custom));
  d->AddInt(QStringLiteral("type"), QStringLiteral("Number"), int(current), 0, 2147483647);
  QComboBox* box = d->ChoiceBox(QStringLiteral("name"));
  QSpinBox* number = d->IntBox(QStringLiteral("type"));
  QObject::connect(box, qOverload<int>(&QComboBox::currentIndexChanged), d,
                   [number, custom](int index) {
                     if (index < 0 || index >= custom) return;
                     QSignalBlocker block(number);
                     number->setValue(v1::NodeType_descriptor()->value(index)->number());
                   });
  QObject::connect(number, qOverload<int>(&QSpinBox::valueChanged), d, [box, custom](int v) {
    QSignalBlocker block(box);
    box->setCurrentIndex(ChoiceOf(v, custom));
  });
  c.Open(d, [&c, d, n] {
    v1::Command cmd;
    auto* op = cmd.mutable_set_type();
    AddNodes(op, n);
    const int type = d->Int(QStringLiteral("type"));
    op->set_type(std::uint32_t(type));
    // "Set type soma", "Set type 12".
    c.Send({cmd}, QStringLiteral("Set type %1")
                      .arg(type < 7 ? QString::fromStdString(TypeName(std::uint32_t(type)))
                                    : QString::number(type)));
  });
}

const ActionRegistration kSetType{{
    .id = "set-type",
    .label = "Set type...",
    .shortcut = "Y",
    .tip = "Set the SWC type of the selected nodes (soma, axon, dendrite... or a number)",
    .order = 200,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
