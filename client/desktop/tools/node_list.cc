#include "client/desktop/tools/node_list.h"

#include <QRegularExpression>
#include <QStringList>
#include <unordered_set>

namespace skeletonlab::desktop {

std::optional<std::vector<std::uint64_t>> ParseNodeList(const QString& text, QString* error) {
  auto fail = [&](const QString& why) -> std::optional<std::vector<std::uint64_t>> {
    if (error) *error = why;
    return std::nullopt;
  };
  QStringList items;
  for (const QString& item : text.split(QRegularExpression(QStringLiteral("[,\\s]+"))))
    if (!item.isEmpty()) items << item;
  if (items.isEmpty()) return fail(QStringLiteral("no node ids"));
  std::vector<std::uint64_t> ids;
  std::unordered_set<std::uint64_t> seen;
  auto number = [](const QString& s, std::uint64_t* out) {
    bool ok = false;
    *out = s.toULongLong(&ok);
    return ok && !s.startsWith(QLatin1Char('+'));
  };
  for (const QString& item : items) {
    std::uint64_t first = 0, last = 0;
    const int dash = item.indexOf(QLatin1Char('-'));
    if (dash < 0) {
      if (!number(item, &first)) return fail(QStringLiteral("\"%1\" is not a node id").arg(item));
      last = first;
    } else if (!number(item.left(dash), &first) || !number(item.mid(dash + 1), &last)) {
      return fail(QStringLiteral("\"%1\" is not a node id or a range A-B").arg(item));
    } else if (last < first) {
      return fail(QStringLiteral("the range %1 ends below its start").arg(item));
    }
    if (last - first >= kMaxListedNodes || ids.size() + (last - first) >= kMaxListedNodes)
      return fail(QStringLiteral("more than %1 node ids").arg(kMaxListedNodes));
    for (std::uint64_t id = first;; ++id) {
      if (seen.insert(id).second) ids.push_back(id);
      if (id == last) break;
    }
  }
  return ids;
}

}  // namespace skeletonlab::desktop
