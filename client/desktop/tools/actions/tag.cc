// tag and untag: add a tag to the selected nodes (typed, or one of the
// document's tags), or remove one of the tags they carry.
#include <map>

#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Tag(ActionContext& c) {
  if (!c.NeedNodes(1, SIZE_MAX, QStringLiteral("Tag"))) return;
  auto n = c.SelectedNodes();
  // The document's tags, the most used first, to pick from.
  std::vector<std::pair<std::uint64_t, std::string>> used;
  for (const auto& [tag, count] : c.mirror().tag_counts()) used.push_back({count, tag});
  std::stable_sort(used.begin(), used.end(),
                   [](const auto& x, const auto& y) { return x.first > y.first; });
  QStringList tags;
  for (const auto& [count, tag] : used) tags << QString::fromStdString(tag);
  auto* d = c.Form(QStringLiteral("tag"), QStringLiteral("Tag %1").arg(Counted(n.size(), "node", "nodes")),
                   QStringLiteral("A short annotation (\"ends\", \"uncertain\"): 1 to 64 bytes, "
                                  "at most 32 tags on a node. Locked nodes can be tagged too."));
  d->AddText(QStringLiteral("tag"), QStringLiteral("Tag"), QString(), tags,
             QStringLiteral("a new tag, or one of the list"));
  c.Open(d, [&c, d, n] {
    const QString tag = d->Text(QStringLiteral("tag")).trimmed();
    if (tag.isEmpty()) {
      c.Error(QStringLiteral("Tag needs a tag: type one, or pick one of the document's."));
      return;
    }
    v1::Command cmd;
    auto* op = cmd.mutable_tag();
    AddNodes(op, n);
    op->set_tag(tag.toStdString());
    c.Send({cmd}, QStringLiteral("Tag \"%1\"").arg(tag));
  });
}

void Untag(ActionContext& c) {
  if (!c.NeedNodes(1, SIZE_MAX, QStringLiteral("Untag"))) return;
  auto n = c.SelectedNodes();
  // The tags the selection carries, with how many of its nodes carry each.
  std::map<std::string, std::size_t> carried;
  for (std::uint64_t id : n)
    for (const std::string& t : c.mirror().Tags(id)) ++carried[t];
  if (carried.empty()) {
    c.Error(n.size() == 1 ? QStringLiteral("Untag: the selected node has no tag.")
                          : QStringLiteral("Untag: none of the %1 selected nodes has a tag.").arg(n.size()));
    return;
  }
  QStringList labels;
  std::vector<std::string> tags;
  for (const auto& [tag, count] : carried) {
    labels << QStringLiteral("%1 (%2 of %3)")
                  .arg(QString::fromStdString(tag))
                  .arg(count)
                  .arg(n.size());
    tags.push_back(tag);
  }
  auto* d = c.Form(QStringLiteral("untag"), QStringLiteral("Untag %1").arg(Counted(n.size(), "node", "nodes")),
                   QStringLiteral("Remove a tag from the selected nodes that carry it."));
  d->AddChoice(QStringLiteral("tag"), QStringLiteral("Tag"), labels);
  c.Open(d, [&c, d, n, tags] {
    int i = d->Choice(QStringLiteral("tag"));
    if (i < 0 || std::size_t(i) >= tags.size()) return;
    v1::Command cmd;
    auto* op = cmd.mutable_untag();
    AddNodes(op, n);
    op->set_tag(tags[std::size_t(i)]);
    c.Send({cmd}, QStringLiteral("Untag \"%1\"").arg(QString::fromStdString(tags[std::size_t(i)])));
  });
}

const ActionRegistration kTag{{
    .id = "tag",
    .label = "Tag...",
    .shortcut = "K",
    .tip = "Add a tag to the selected nodes (a new one or one of the document's)",
    .order = 210,
    .run = Tag,
}};
const ActionRegistration kUntag{{
    .id = "untag",
    .label = "Untag...",
    .shortcut = "Shift+K",
    .tip = "Remove one of the selected nodes' tags from them",
    .order = 220,
    .run = Untag,
}};

}  // namespace
}  // namespace skeletonlab::desktop
