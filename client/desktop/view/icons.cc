#include "client/desktop/view/icons.h"

#include <QPainter>
#include <QPainterPath>
#include <QPixmap>
#include <cmath>
#include <functional>
#include <map>

namespace skeletonlab::desktop {

namespace {

const QColor kRed(220, 40, 40), kGreen(40, 170, 60), kBlue(40, 90, 230), kGrey(150, 150, 145),
    kInk(45, 50, 60), kOrange(255, 140, 0);

void Dot(QPainter& p, QPointF c, QColor col, double r = 3.2) {
  p.setPen(QPen(kInk, 0.8));
  p.setBrush(col);
  p.drawEllipse(c, r, r);
}

void Line(QPainter& p, QPointF a, QPointF b, double w = 1.8, QColor col = kInk) {
  p.setPen(QPen(col, w, Qt::SolidLine, Qt::RoundCap));
  p.drawLine(a, b);
}

// The four corners of a viewfinder, for the framing icons.
void FrameCorners(QPainter& p) {
  p.setPen(QPen(kInk, 2));
  for (QPointF c : {QPointF(5, 5), QPointF(27, 5), QPointF(5, 27), QPointF(27, 27)}) {
    double sx = c.x() < 16 ? 1 : -1, sy = c.y() < 16 ? 1 : -1;
    p.drawLine(c, c + QPointF(6 * sx, 0));
    p.drawLine(c, c + QPointF(0, 6 * sy));
  }
}

// A badge in the lower right: '+', '-', 'x'.
void Badge(QPainter& p, char symbol, QColor col) {
  QPointF c(24, 24);
  p.setPen(Qt::NoPen);
  p.setBrush(col);
  p.drawEllipse(c, 6.5, 6.5);
  p.setPen(QPen(Qt::white, 2, Qt::SolidLine, Qt::RoundCap));
  if (symbol == '+' || symbol == '-') p.drawLine(c + QPointF(-3.5, 0), c + QPointF(3.5, 0));
  if (symbol == '+') p.drawLine(c + QPointF(0, -3.5), c + QPointF(0, 3.5));
  if (symbol == 'x') {
    p.drawLine(c + QPointF(-3, -3), c + QPointF(3, 3));
    p.drawLine(c + QPointF(-3, 3), c + QPointF(3, -3));
  }
}

void Arrow(QPainter& p, QPointF a, QPointF b, QColor col = kInk) {
  Line(p, a, b, 2, col);
  QPointF d = b - a;
  double len = std::hypot(d.x(), d.y());
  if (len < 1) return;
  d /= len;
  QPointF n(-d.y(), d.x());
  QPolygonF head;
  head << b + d * 1.5 << b - d * 5 + n * 3.5 << b - d * 5 - n * 3.5;
  p.setPen(Qt::NoPen);
  p.setBrush(col);
  p.drawPolygon(head);
}

// A small branch: leaf - joint - joint - branching.
void Chain(QPainter& p, QColor branch_col = kInk, double w = 1.8) {
  QPointF a(5, 22), b(11, 14), c(18, 11), d(26, 6);
  Line(p, a, b, w, branch_col);
  Line(p, b, c, w, branch_col);
  Line(p, c, d, w, branch_col);
  Dot(p, a, kGreen);
  Dot(p, b, kGrey, 2.6);
  Dot(p, c, kGrey, 2.6);
  Dot(p, d, kRed);
}

// Type colours as the view draws them (view/renderer.cc: TypeColor).
const QColor kSoma(62, 62, 72), kAxon(220, 45, 45), kBasal(40, 95, 230), kApical(195, 45, 200);

// A luggage tag, pointing left, with its eyelet.
void TagShape(QPainter& p, QColor fill) {
  QPolygonF tag;
  tag << QPointF(3, 16) << QPointF(11, 7) << QPointF(27, 7) << QPointF(27, 25) << QPointF(11, 25);
  p.setPen(QPen(kInk, 1.5, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
  p.setBrush(fill);
  p.drawPolygon(tag);
  p.setBrush(Qt::white);
  p.drawEllipse(QPointF(11, 16), 2.2, 2.2);
}

// A padlock, its shackle closed or raised open (its left leg out of the body).
void Padlock(QPainter& p, bool open) {
  const double lift = open ? 5 : 0;
  p.setPen(QPen(kInk, 2.4, Qt::SolidLine, Qt::FlatCap));
  p.setBrush(Qt::NoBrush);
  QPainterPath shackle;
  shackle.moveTo(10, 16 - lift);
  shackle.lineTo(10, 10 - lift);
  shackle.arcTo(QRectF(10, 4 - lift, 12, 12), 180, -180);
  shackle.lineTo(22, 16);
  p.drawPath(shackle);
  p.setPen(QPen(kInk, 1.4));
  p.setBrush(QColor(230, 180, 60));
  p.drawRoundedRect(QRectF(7, 15, 18, 13), 2, 2);
  p.setBrush(kInk);
  p.drawEllipse(QPointF(16, 21), 1.8, 1.8);
}

using Painter = std::function<void(QPainter&)>;

const std::map<QString, Painter>& Painters() {
  static const std::map<QString, Painter> kPainters = {
      {"file.open",
       [](QPainter& p) {
         p.setPen(QPen(kInk, 1.5));
         p.setBrush(QColor(250, 210, 110));
         QPolygonF folder;
         folder << QPointF(3, 9) << QPointF(12, 9) << QPointF(14, 12) << QPointF(29, 12)
                << QPointF(29, 27) << QPointF(3, 27);
         p.drawPolygon(folder);
       }},
      {"file.import",
       [](QPainter& p) {
         Chain(p);
         Arrow(p, QPointF(24, 30), QPointF(24, 17), kBlue);
       }},
      {"edit.undo",
       [](QPainter& p) {
         QPainterPath path;
         path.moveTo(25, 24);
         path.cubicTo(27, 10, 12, 6, 8, 14);
         p.setPen(QPen(kInk, 2.4, Qt::SolidLine, Qt::RoundCap));
         p.setBrush(Qt::NoBrush);
         p.drawPath(path);
         QPolygonF head;
         head << QPointF(4, 9) << QPointF(12, 11) << QPointF(5, 18);
         p.setPen(Qt::NoPen);
         p.setBrush(kInk);
         p.drawPolygon(head);
       }},
      {"edit.redo",
       [](QPainter& p) {
         QPainterPath path;
         path.moveTo(7, 24);
         path.cubicTo(5, 10, 20, 6, 24, 14);
         p.setPen(QPen(kInk, 2.4, Qt::SolidLine, Qt::RoundCap));
         p.setBrush(Qt::NoBrush);
         p.drawPath(path);
         QPolygonF head;
         head << QPointF(28, 9) << QPointF(20, 11) << QPointF(27, 18);
         p.setPen(Qt::NoPen);
         p.setBrush(kInk);
         p.drawPolygon(head);
       }},
      {"mode.node",
       [](QPainter& p) {
         Chain(p);
         p.setPen(QPen(kOrange, 2));
         p.setBrush(Qt::NoBrush);
         p.drawEllipse(QPointF(18, 11), 6, 6);
       }},
      {"mode.branch", [](QPainter& p) { Chain(p, kOrange, 4); }},
      {"handle.none",
       [](QPainter& p) {
         QPolygonF cursor;
         cursor << QPointF(9, 4) << QPointF(9, 26) << QPointF(14, 21) << QPointF(18, 29)
                << QPointF(21, 28) << QPointF(17, 20) << QPointF(24, 20);
         p.setPen(QPen(kInk, 1.4));
         p.setBrush(Qt::white);
         p.drawPolygon(cursor);
       }},
      {"handle.move",
       [](QPainter& p) {
         QPointF c(11, 21);
         Arrow(p, c, QPointF(28, 21), kRed);
         Arrow(p, c, QPointF(11, 4), kGreen);
         Arrow(p, c, QPointF(3, 29), kBlue);
       }},
      {"handle.rotate",
       [](QPainter& p) {
         p.setBrush(Qt::NoBrush);
         p.setPen(QPen(kRed, 2));
         p.drawEllipse(QPointF(16, 16), 12, 5);
         p.setPen(QPen(kGreen, 2));
         p.drawEllipse(QPointF(16, 16), 5, 12);
         p.setPen(QPen(kBlue, 2));
         p.drawEllipse(QPointF(16, 16), 10, 10);
       }},
      {"view.front",
       [](QPainter& p) {
         p.setPen(QPen(kInk, 1.6));
         p.setBrush(QColor(200, 215, 240));
         p.drawRect(QRectF(7, 7, 18, 18));
         p.setFont(QFont(QStringLiteral("Sans"), 9, QFont::Bold));
         p.drawText(QRectF(7, 7, 18, 18), Qt::AlignCenter, QStringLiteral("F"));
       }},
      {"view.side",
       [](QPainter& p) {
         p.setPen(QPen(kInk, 1.6));
         p.setBrush(QColor(200, 240, 210));
         QPolygonF side;
         side << QPointF(9, 9) << QPointF(23, 5) << QPointF(23, 27) << QPointF(9, 23);
         p.drawPolygon(side);
         p.setFont(QFont(QStringLiteral("Sans"), 9, QFont::Bold));
         p.drawText(QRectF(9, 7, 14, 18), Qt::AlignCenter, QStringLiteral("S"));
       }},
      {"view.top",
       [](QPainter& p) {
         p.setPen(QPen(kInk, 1.6));
         p.setBrush(QColor(240, 225, 200));
         QPolygonF top;
         top << QPointF(4, 20) << QPointF(14, 10) << QPointF(28, 10) << QPointF(18, 20);
         p.drawPolygon(top);
         p.setFont(QFont(QStringLiteral("Sans"), 8, QFont::Bold));
         p.drawText(QRectF(8, 10, 16, 10), Qt::AlignCenter, QStringLiteral("T"));
       }},
      {"view.fit",
       [](QPainter& p) {
         FrameCorners(p);
         Dot(p, QPointF(16, 16), kRed, 4);
       }},
      {"view.frame_selection",
       [](QPainter& p) {
         FrameCorners(p);
         Line(p, QPointF(11, 20), QPointF(21, 12), 1.6);
         p.setPen(QPen(kOrange, 1.6));
         p.setBrush(Qt::NoBrush);
         p.drawEllipse(QPointF(11, 20), 4.2, 4.2);
         p.drawEllipse(QPointF(21, 12), 4.2, 4.2);
         Dot(p, QPointF(11, 20), kGreen, 2.2);
         Dot(p, QPointF(21, 12), kRed, 2.2);
       }},
      {"view.balls",
       [](QPainter& p) {
         p.setPen(QPen(kBlue, 1.2));
         p.setBrush(QColor(120, 160, 240, 90));
         p.drawEllipse(QPointF(12, 18), 9, 9);
         p.drawEllipse(QPointF(22, 12), 7, 7);
         Dot(p, QPointF(12, 18), kGrey, 2.4);
         Dot(p, QPointF(22, 12), kGrey, 2.4);
       }},
      {"view.mesh",
       [](QPainter& p) {
         p.setPen(QPen(QColor(60, 90, 150), 1.2));
         p.setBrush(QColor(140, 175, 225, 120));
         p.drawEllipse(QRectF(4, 7, 24, 18));
         Line(p, QPointF(9, 16), QPointF(23, 16), 1.6);
         Dot(p, QPointF(9, 16), kGreen, 2.4);
         Dot(p, QPointF(23, 16), kGreen, 2.4);
       }},
      {"add-node",
       [](QPainter& p) {
         Line(p, QPointF(6, 20), QPointF(16, 10));
         Dot(p, QPointF(6, 20), kGreen);
         Dot(p, QPointF(16, 10), kGrey);
         Badge(p, '+', kGreen);
       }},
      {"remove",
       [](QPainter& p) {
         Line(p, QPointF(4, 18), QPointF(14, 10));
         Dot(p, QPointF(4, 18), kGrey);
         Dot(p, QPointF(14, 10), kRed);
         Badge(p, 'x', kRed);
       }},
      {"midpoint",
       [](QPainter& p) {
         Line(p, QPointF(4, 22), QPointF(28, 10));
         Dot(p, QPointF(4, 22), kGrey);
         Dot(p, QPointF(28, 10), kGrey);
         Dot(p, QPointF(16, 16), kOrange, 3.6);
       }},
      {"slide",
       [](QPainter& p) {
         Line(p, QPointF(4, 20), QPointF(28, 20));
         Dot(p, QPointF(4, 20), kGrey);
         Dot(p, QPointF(28, 20), kGrey);
         Dot(p, QPointF(18, 20), kOrange, 3.6);
         Arrow(p, QPointF(12, 10), QPointF(24, 10));
       }},
      {"link",
       [](QPainter& p) {
         Line(p, QPointF(6, 22), QPointF(26, 10), 2.2, kBlue);
         Dot(p, QPointF(6, 22), kGreen);
         Dot(p, QPointF(26, 10), kGreen);
       }},
      {"unlink",
       [](QPainter& p) {
         Line(p, QPointF(6, 22), QPointF(13, 18));
         Line(p, QPointF(19, 14), QPointF(26, 10));
         Dot(p, QPointF(6, 22), kGrey);
         Dot(p, QPointF(26, 10), kGrey);
         p.setPen(QPen(kRed, 2));
         p.drawLine(QPointF(12, 10), QPointF(20, 22));
       }},
      {"merge",
       [](QPainter& p) {
         Arrow(p, QPointF(5, 8), QPointF(13, 14), kInk);
         Arrow(p, QPointF(27, 8), QPointF(19, 14), kInk);
         Dot(p, QPointF(16, 20), kRed, 4.2);
       }},
      {"articulation",
       [](QPainter& p) {
         Line(p, QPointF(4, 24), QPointF(16, 12));
         Line(p, QPointF(16, 12), QPointF(28, 22));
         Dot(p, QPointF(4, 24), kGrey);
         Dot(p, QPointF(28, 22), kGrey);
         Dot(p, QPointF(16, 12), kBlue, 4.2);
       }},
      {"set-radius",
       [](QPainter& p) {
         p.setPen(QPen(kBlue, 1.2));
         p.setBrush(QColor(120, 160, 240, 90));
         p.drawEllipse(QPointF(15, 15), 11, 11);
         Dot(p, QPointF(15, 15), kGrey, 2.4);
         Arrow(p, QPointF(15, 15), QPointF(25, 10), kInk);
       }},
      {"prune",
       [](QPainter& p) {
         Chain(p);
         p.setPen(QPen(kRed, 2));
         p.drawLine(QPointF(2, 17), QPointF(10, 27));
         p.drawLine(QPointF(2, 27), QPointF(10, 17));
       }},
      {"remove-branch",
       [](QPainter& p) {
         Chain(p, kOrange, 3.2);
         Badge(p, 'x', kRed);
       }},
      {"remove-spurious",
       [](QPainter& p) {
         Line(p, QPointF(4, 16), QPointF(28, 16));
         Line(p, QPointF(16, 16), QPointF(19, 8), 1.6, kOrange);
         Dot(p, QPointF(4, 16), kGreen);
         Dot(p, QPointF(28, 16), kGreen);
         Dot(p, QPointF(16, 16), kRed);
         Dot(p, QPointF(19, 8), kGreen, 2.4);
         Badge(p, '-', kRed);
       }},
      {"resample",
       [](QPainter& p) {
         QPainterPath path;
         path.moveTo(4, 22);
         path.cubicTo(10, 4, 20, 28, 28, 10);
         p.setPen(QPen(kInk, 1.8));
         p.setBrush(Qt::NoBrush);
         p.drawPath(path);
         for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) Dot(p, path.pointAtPercent(t), kGrey, 2.6);
       }},
      {"approximate",
       [](QPainter& p) {
         QPolygonF poly;
         poly << QPointF(4, 22) << QPointF(12, 8) << QPointF(20, 20) << QPointF(28, 8);
         p.setPen(QPen(kInk, 1.8));
         p.setBrush(Qt::NoBrush);
         p.drawPolyline(poly);
         for (QPointF q : poly) Dot(p, q, kGrey, 2.6);
         p.setPen(QPen(kOrange, 1.2, Qt::DashLine));
         p.drawLine(QPointF(4, 22), QPointF(28, 8));
       }},
      {"smooth",
       [](QPainter& p) {
         QPainterPath path;
         path.moveTo(4, 20);
         path.cubicTo(12, 8, 20, 24, 28, 12);
         p.setPen(QPen(kBlue, 2.4));
         p.setBrush(Qt::NoBrush);
         p.drawPath(path);
         QPolygonF rough;
         rough << QPointF(4, 20) << QPointF(10, 8) << QPointF(16, 22) << QPointF(22, 10)
               << QPointF(28, 12);
         p.setPen(QPen(kGrey, 1.2, Qt::DashLine));
         p.drawPolyline(rough);
       }},
      {"fix-external",
       [](QPainter& p) {
         p.setPen(QPen(QColor(60, 90, 150), 1.4));
         p.setBrush(QColor(140, 175, 225, 120));
         p.drawEllipse(QRectF(2, 8, 20, 18));
         Dot(p, QPointF(27, 8), kRed, 3);
         Arrow(p, QPointF(25, 10), QPointF(16, 16), kInk);
       }},
      {"recenter",
       [](QPainter& p) {
         p.setPen(QPen(QColor(60, 90, 150), 1.6));
         p.setBrush(QColor(140, 175, 225, 120));
         p.drawEllipse(QRectF(4, 6, 24, 20));
         p.setPen(QPen(kInk, 1, Qt::DashLine));
         p.drawLine(QPointF(16, 6), QPointF(16, 26));
         p.drawLine(QPointF(4, 16), QPointF(28, 16));
         Dot(p, QPointF(16, 16), kOrange, 3.4);
       }},
      {"view.color_by_type",
       [](QPainter& p) {
         // A soma with an axon and two dendrites, each in its type's colour.
         Line(p, QPointF(12, 14), QPointF(4, 26), 2.2, kAxon);
         Line(p, QPointF(12, 14), QPointF(28, 5), 2.2, kBasal);
         Line(p, QPointF(12, 14), QPointF(28, 24), 2.2, kApical);
         Dot(p, QPointF(4, 26), kAxon, 2.8);
         Dot(p, QPointF(28, 5), kBasal, 2.8);
         Dot(p, QPointF(28, 24), kApical, 2.8);
         Dot(p, QPointF(12, 14), kSoma, 5.5);
       }},
      {"set-type",
       [](QPainter& p) {
         Line(p, QPointF(6, 24), QPointF(16, 10));
         Line(p, QPointF(16, 10), QPointF(27, 18));
         Dot(p, QPointF(6, 24), kAxon, 3.6);
         Dot(p, QPointF(16, 10), kSoma, 4.6);
         Dot(p, QPointF(27, 18), kBasal, 3.6);
       }},
      {"tag", [](QPainter& p) { TagShape(p, QColor(250, 215, 120)); }},
      {"untag",
       [](QPainter& p) {
         TagShape(p, QColor(235, 235, 230));
         Badge(p, '-', kRed);
       }},
      {"lock", [](QPainter& p) { Padlock(p, false); }},
      {"unlock", [](QPainter& p) { Padlock(p, true); }},
      {"check",
       [](QPainter& p) {
         p.setPen(QPen(kInk, 1.4));
         p.setBrush(Qt::white);
         p.drawRect(QRectF(6, 4, 20, 24));
         p.setPen(QPen(kGreen, 2.6, Qt::SolidLine, Qt::RoundCap));
         p.drawLine(QPointF(10, 16), QPointF(14, 21));
         p.drawLine(QPointF(14, 21), QPointF(22, 9));
       }},
      {"review.mode",
       [](QPainter& p) {
         // A branch in a reviewer's colour, one node of it ringed stale, and
         // a tick.
         const QColor reviewer(67, 99, 216);
         Line(p, QPointF(4, 26), QPointF(12, 16), 3.2, reviewer);
         Line(p, QPointF(12, 16), QPointF(21, 12), 1.8);
         Dot(p, QPointF(4, 26), kGreen, 3);
         Dot(p, QPointF(12, 16), reviewer, 3.4);
         p.setPen(QPen(QColor(214, 96, 0), 1.6, Qt::DashLine));
         p.setBrush(Qt::NoBrush);
         p.drawEllipse(QPointF(21, 12), 5, 5);
         Dot(p, QPointF(21, 12), kGrey, 2.4);
         p.setPen(QPen(kGreen, 2.6, Qt::SolidLine, Qt::RoundCap));
         p.drawLine(QPointF(18, 26), QPointF(22, 29));
         p.drawLine(QPointF(22, 29), QPointF(29, 19));
       }},
      {"review.next",
       [](QPainter& p) {
         FrameCorners(p);
         Chain(p, QColor(150, 150, 145), 1.8);
         Arrow(p, QPointF(20, 26), QPointF(27, 19), kOrange);
       }},
  };
  return kPainters;
}

QPixmap Render(const Painter& painter, int size, qreal dpr) {
  QPixmap pm(int(size * dpr), int(size * dpr));
  pm.setDevicePixelRatio(dpr);
  pm.fill(Qt::transparent);
  QPainter p(&pm);
  p.setRenderHint(QPainter::Antialiasing);
  p.scale(size / 32.0, size / 32.0);
  painter(p);
  p.end();
  return pm;
}

}  // namespace

QIcon ActionIcon(const QString& id) {
  const auto& painters = Painters();
  auto it = painters.find(id);
  Painter painter =
      it != painters.end() ? it->second : [](QPainter& p) { Dot(p, QPointF(16, 16), kGrey, 5); };
  QIcon icon;
  for (int size : {16, 24, 32})
    for (qreal dpr : {1.0, 2.0}) icon.addPixmap(Render(painter, size, dpr));
  return icon;
}

}  // namespace skeletonlab::desktop
