#include "client/desktop/tools/command_parts.h"

#include <QStringList>
#include <algorithm>

#include "skeletonlab/v1/catalog.h"  // ValueName
#include "skeletonlab/v1/types.pb.h"

namespace skeletonlab::desktop {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

namespace {
// "Basal_dendrite", "basal-dendrite ", "BASAL  DENDRITE": "basal dendrite".
QString Normalized(QString name) {
  name = name.toLower();
  name.replace(QLatin1Char('_'), QLatin1Char(' '));
  name.replace(QLatin1Char('-'), QLatin1Char(' '));
  return name.simplified();
}
}  // namespace

std::optional<std::vector<std::uint32_t>> ParseTypeList(const QString& text, QString* error) {
  std::vector<std::uint32_t> out;
  auto add = [&out](std::uint32_t t) {
    if (std::find(out.begin(), out.end(), t) == out.end()) out.push_back(t);
  };
  const auto* e = v1::NodeType_descriptor();
  for (const QString& raw : text.split(QLatin1Char(','))) {
    const QString item = raw.trimmed();
    if (item.isEmpty()) continue;
    bool ok = false;
    const uint number = item.toUInt(&ok);
    if (ok) {
      add(std::uint32_t(number));
      continue;
    }
    const QString name = Normalized(item);
    bool found = false;
    for (int i = 0; i < e->value_count(); ++i) {
      const auto* v = e->value(i);
      if (Normalized(QString::fromStdString(v1::ValueName(v, ' '))) != name) continue;
      add(std::uint32_t(v->number()));
      found = true;
      break;
    }
    if (!found) {
      if (error)
        *error = QStringLiteral("\"%1\" is neither a type number nor a type name").arg(item);
      return std::nullopt;
    }
  }
  if (out.empty()) {
    if (error) *error = QStringLiteral("no type given");
    return std::nullopt;
  }
  return out;
}

v1::Vec3 Vec(QVector3D v) {
  v1::Vec3 out;
  out.set_x(v.x());
  out.set_y(v.y());
  out.set_z(v.z());
  return out;
}

v1::Link ToLink(LinkPair l) {
  v1::Link out;
  out.set_a(std::min(l.first, l.second));
  out.set_b(std::max(l.first, l.second));
  return out;
}

v1::Rotation AxisAngle(QVector3D axis, double degrees) {
  v1::Rotation r;
  *r.mutable_axis_angle()->mutable_axis() = Vec(axis);
  r.mutable_axis_angle()->set_angle(degrees * kPi / 180.0);
  return r;
}

v1::Rotation Rotation(QQuaternion q) {
  v1::Rotation r;
  v1::Quaternion* out = r.mutable_quaternion();
  out->set_w(q.scalar());
  out->set_x(q.x());
  out->set_y(q.y());
  out->set_z(q.z());
  return r;
}

}  // namespace skeletonlab::desktop
