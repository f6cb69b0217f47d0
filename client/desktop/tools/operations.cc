#include "client/desktop/tools/operations.h"

#include <QKeySequence>
#include <QtGlobal>
#include <algorithm>
#include <map>
#include <set>

namespace skeletonlab::desktop {

namespace {

std::vector<ActionDef>& Registered() {
  static std::vector<ActionDef> defs;
  return defs;
}

QString MenuOf(v1::OperationGroup group) {
  switch (group) {
    case v1::OPERATION_GROUP_NODE:
      return QStringLiteral("Node");
    case v1::OPERATION_GROUP_BRANCH:
      return QStringLiteral("Branch");
    default:
      return QStringLiteral("Skeleton");
  }
}

ActionScope ScopeOf(v1::OperationGroup group) {
  switch (group) {
    case v1::OPERATION_GROUP_NODE:
      return ActionScope::kNodeMode;
    case v1::OPERATION_GROUP_BRANCH:
      return ActionScope::kBranchMode;
    default:
      return ActionScope::kAlways;
  }
}

// "remove nodes (...)" as a tooltip writes it: "Remove nodes (...)".
QString Sentence(const std::string& summary) {
  QString s = QString::fromStdString(summary);
  if (!s.isEmpty()) s[0] = s[0].toUpper();
  return s;
}

// The document menus: their actions are disabled without an open document.
bool DocumentMenu(const QString& menu) {
  static const std::set<QString> kMenus = {QStringLiteral("Edit"),     QStringLiteral("Select"),
                                           QStringLiteral("Node"),     QStringLiteral("Branch"),
                                           QStringLiteral("Skeleton"), QStringLiteral("Review"),
                                           QStringLiteral("Document")};
  return kMenus.count(menu) > 0;
}

ActionSpec Resolve(const ActionDef& def) {
  ActionSpec spec;
  spec.id = QString::fromUtf8(def.id);
  const v1::Operation* op = v1::FindOperation(def.operation ? def.operation : def.id);
  if (def.operation && !op)
    qWarning("skeletonlab-desktop: action %s names an unknown operation %s", def.id,
             def.operation);
  spec.operation = op;
  spec.label = QString::fromUtf8(def.label ? def.label : def.id);
  spec.menu = def.menu ? QString::fromUtf8(def.menu)
              : op     ? MenuOf(op->info.group())
                       : QStringLiteral("Skeleton");
  spec.shortcut = QString::fromUtf8(def.shortcut);
  spec.tip = def.tip_text ? def.tip_text()
             : def.tip    ? QString::fromUtf8(def.tip)
             : op         ? Sentence(op->summary)
                          : QString();
  spec.scope = def.scope ? *def.scope : op ? ScopeOf(op->info.group()) : ActionScope::kAlways;
  spec.toolbar = def.toolbar;
  spec.checkable = def.checkable;
  spec.needs_document = def.needs_document || DocumentMenu(spec.menu);
  spec.run = def.run;
  spec.checked = def.checked;
  spec.enabled = def.enabled;
  return spec;
}

std::vector<ActionSpec> Build() {
  std::vector<std::pair<int, ActionSpec>> ordered;
  std::set<QString> ids;
  std::set<const v1::Operation*> covered;
  for (const ActionDef& def : Registered()) {
    if (!def.id || !ids.insert(QString::fromUtf8(def.id)).second) {
      qWarning("skeletonlab-desktop: action %s registered twice", def.id ? def.id : "(no id)");
      continue;
    }
    ActionSpec spec = Resolve(def);
    if (spec.operation) covered.insert(spec.operation);
    ordered.emplace_back(def.order, std::move(spec));
  }
  // Operations that no action file handles yet.
  for (const v1::Operation& op : v1::Operations())
    if (!covered.count(&op) && !ids.count(QString::fromStdString(op.name()))) {
      ActionSpec spec = GenericAction(op);
      spec.menu = MenuOf(op.info.group());
      spec.scope = ScopeOf(op.info.group());
      spec.tip = Sentence(op.summary);
      spec.needs_document = true;
      ordered.emplace_back(1000, std::move(spec));
    }

  const std::vector<QString>& menus = ActionMenus();
  auto menu_rank = [&](const QString& m) {
    auto it = std::find(menus.begin(), menus.end(), m);
    return int(it - menus.begin());
  };
  std::stable_sort(ordered.begin(), ordered.end(), [&](const auto& x, const auto& y) {
    int mx = menu_rank(x.second.menu), my = menu_rank(y.second.menu);
    if (mx != my) return mx < my;
    if (x.second.menu != y.second.menu) return x.second.menu < y.second.menu;
    if (x.first != y.first) return x.first < y.first;
    return x.second.id < y.second.id;
  });
  std::vector<ActionSpec> out;
  out.reserve(ordered.size());
  for (auto& [order, spec] : ordered) out.push_back(std::move(spec));
  return out;
}

}  // namespace

ActionRegistration::ActionRegistration(ActionDef def) { Registered().push_back(std::move(def)); }

const std::vector<QString>& ActionMenus() {
  static const std::vector<QString> kMenus = {QStringLiteral("File"),     QStringLiteral("Edit"),
                                              QStringLiteral("Select"),   QStringLiteral("View"),
                                              QStringLiteral("Node"),     QStringLiteral("Branch"),
                                              QStringLiteral("Skeleton"), QStringLiteral("Review"),
                                              QStringLiteral("Document"), QStringLiteral("Help")};
  return kMenus;
}

const std::vector<ActionSpec>& ActionCatalog() {
  static const std::vector<ActionSpec> kActions = Build();
  return kActions;
}

const ActionSpec* FindAction(std::string_view id) {
  const QString key = QString::fromUtf8(id.data(), int(id.size()));
  for (const ActionSpec& a : ActionCatalog())
    if (a.id == key) return &a;
  return nullptr;
}

QString ActionTooltip(const ActionSpec& spec) {
  QString label = spec.label;
  label.remove(QStringLiteral("..."));
  QString key = QKeySequence(spec.shortcut).toString(QKeySequence::NativeText);
  QString head = key.isEmpty() ? label : QStringLiteral("%1 (%2)").arg(label, key);
  return QStringLiteral("%1: %2").arg(head, spec.tip);
}

}  // namespace skeletonlab::desktop
