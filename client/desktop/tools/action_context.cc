#include "client/desktop/tools/action_context.h"

#include <QAction>
#include <QComboBox>
#include <QDialog>
#include <algorithm>

#include "client/desktop/model/error_text.h"
#include "client/desktop/tools/command_parts.h"
#include "client/desktop/view/dialogs.h"
#include "client/desktop/view/main_window.h"

namespace skeletonlab::desktop {

Session* ActionContext::session() const { return window_->session(); }
DocumentModel* ActionContext::model() const { return window_->model(); }
const DocumentMirror& ActionContext::mirror() const { return window_->model()->mirror(); }
Commander* ActionContext::commander() const { return window_->commander(); }
Viewport* ActionContext::viewport() const { return window_->viewport(); }
Interaction* ActionContext::interaction() const { return window_->viewport()->interaction(); }
QAction* ActionContext::action(const QString& id) const { return window_->action(id); }

bool ActionContext::node_mode() const {
  return interaction()->mode() == Interaction::Mode::kNode;
}

bool ActionContext::has_document() const { return !model()->document().isEmpty(); }

std::vector<std::uint64_t> ActionContext::SelectedNodes() const {
  const SelectionSet& sel = model()->selection();
  std::vector<std::uint64_t> v(sel.nodes.begin(), sel.nodes.end());
  std::sort(v.begin(), v.end());
  return v;
}

std::vector<LinkPair> ActionContext::SelectedBranches() const {
  return model()->selection().branches;
}

bool ActionContext::NeedNodes(std::size_t min, std::size_t max, const QString& what) {
  std::size_t n = model()->selection().nodes.size();
  if (n >= min && n <= max) return true;
  QString count = min == max            ? QString::number(min)
                  : max > 1'000'000'000 ? QStringLiteral("at least %1").arg(min)
                                        : QStringLiteral("%1 to %2").arg(min).arg(max);
  Error(QStringLiteral("%1 needs %2 selected %3; %4 selected.")
            .arg(what, count,
                 QString::fromUtf8(min == 1 && max == 1 ? "node" : "nodes"))
            .arg(n));
  return false;
}

bool ActionContext::NeedBranches(const QString& what) {
  if (!model()->selection().branches.empty()) return true;
  Error(QStringLiteral("%1 needs selected branches: in branch mode (B), click a branch.").arg(what));
  return false;
}

QVector3D ActionContext::Centroid(const std::vector<std::uint64_t>& nodes) const {
  QVector3D sum;
  int n = 0;
  for (std::uint64_t id : nodes) {
    if (!mirror().Has(id)) continue;
    const NodeRecord& r = mirror().Node(id);
    sum += QVector3D(r.x, r.y, r.z);
    ++n;
  }
  return n ? sum / float(n) : QVector3D();
}

void ActionContext::Send(std::vector<v1::Command> commands, const QString& label,
                         bool long_running) {
  if (long_running)
    commander()->ApplyLong(std::move(commands), label);
  else
    commander()->Apply(std::move(commands), label);
}

void ActionContext::Error(const QString& text, const std::vector<std::uint64_t>& nodes) {
  window_->ShowError(text, nodes);
}

void ActionContext::Info(const QString& text) { window_->messages()->ShowInfo(text); }

ParameterDialog* ActionContext::Form(const QString& name, const QString& title,
                                     const QString& explanation) {
  auto* d = new ParameterDialog(title, explanation, window_);
  d->setObjectName(QStringLiteral("dialog.") + name);
  return d;
}

void ActionContext::Open(QDialog* dialog, std::function<void()> accepted) {
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  if (accepted) QObject::connect(dialog, &QDialog::accepted, dialog, std::move(accepted));
  dialog->open();
}

void AddBranchScope(ParameterDialog* d, std::size_t selected) {
  QStringList scopes;
  if (selected) scopes << QStringLiteral("the %1 selected").arg(Counted(selected, "branch", "branches"));
  scopes << QStringLiteral("every branch");
  d->AddChoice(QStringLiteral("scope"), QStringLiteral("Apply to"), scopes);
}

bool AllBranches(const ParameterDialog* d, std::size_t selected) {
  return selected == 0 || d->Choice(QStringLiteral("scope")) == 1;
}

namespace {
enum ProtectionChoice { kKeepSomas = 0, kKeepLockedOnly = 1, kKeepTypes = 2 };
}  // namespace

void AddProtection(ParameterDialog* d) {
  d->AddChoice(QStringLiteral("protect"), QStringLiteral("Protected"),
               {QStringLiteral("Keep somas (default)"), QStringLiteral("Keep only locked nodes"),
                QStringLiteral("Keep these types:")});
  d->AddText(QStringLiteral("protect_types"), QStringLiteral("Types kept"), QStringLiteral("soma"),
             {}, QStringLiteral("e.g. 1, axon, basal dendrite"));
  QComboBox* choice = d->ChoiceBox(QStringLiteral("protect"));
  QComboBox* types = d->TextBox(QStringLiteral("protect_types"));
  const QString tip = QStringLiteral(
      "Nodes the operation never removes, merges, moves or resizes. Locked nodes are always "
      "kept; the default also keeps somas (type 1).");
  choice->setToolTip(tip);
  types->setToolTip(
      QStringLiteral("Comma-separated type numbers or names: 0 undefined, 1 soma, "
                     "2 axon, 3 basal dendrite, 4 apical dendrite, 5 fork point, "
                     "6 end point, 7 and up custom"));
  types->setEnabled(false);
  QObject::connect(choice, qOverload<int>(&QComboBox::currentIndexChanged), types,
                   [types](int index) { types->setEnabled(index == kKeepTypes); });
  d->AddCheck([d] {
    if (d->Choice(QStringLiteral("protect")) != kKeepTypes) return QString();
    QString error;
    if (ParseTypeList(d->Text(QStringLiteral("protect_types")), &error)) return QString();
    return QStringLiteral("Types kept: %1 (give numbers or names, separated by commas).")
        .arg(error);
  });
}

std::optional<v1::TypeSet> Protection(const ParameterDialog* d) {
  switch (d->Choice(QStringLiteral("protect"))) {
    case kKeepLockedOnly:
      return v1::TypeSet();
    case kKeepTypes: {
      v1::TypeSet set;
      // Apply's check refused a bad list: this one parses.
      if (auto types = ParseTypeList(d->Text(QStringLiteral("protect_types"))))
        for (std::uint32_t t : *types) set.add_types(t);
      return set;
    }
    default:
      return std::nullopt;
  }
}

}  // namespace skeletonlab::desktop
