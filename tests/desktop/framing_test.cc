// The view against a real skeletonlab-server under Xvfb: framing given nodes
// (--focus, and in the window), the selection (Shift+F, --frame-selection),
// zoom (--zoom, + and -), the fit that leaves a far outlier out instead of
// making the rest a clump, node markers that keep a minimum and a maximum
// size in pixels whatever the radii, crowded joints left to their links,
// a mesh thinner than a pixel that stays visible (its outline), and the
// hemibrain neuron of tests/data with its open mesh (the fit, the check).
#include <gtest/gtest.h>

#include <QApplication>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

#include "client/desktop/tools/node_list.h"
#include "client/desktop/view/dialogs.h"
#include "desktop_test_util.h"

namespace skeletonlab::desktop::testing {
namespace {

class DesktopViewTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { DesktopFixture::StartServer(); }
  static void TearDownTestSuite() { DesktopFixture::StopServer(); }

  void SetUp() override {
    ASSERT_NE(DesktopFixture::server(), nullptr);
    client_ = DesktopFixture::Client();
  }

  static void Key(MainWindow* w, int key, Qt::KeyboardModifiers mods = Qt::NoModifier) {
    QApplication::setActiveWindow(w);
    w->viewport()->setFocus();
    ASSERT_TRUE(WaitFor([&] { return QApplication::activeWindow() == w; }));
    QTest::keyClick(w->viewport(), Qt::Key(key), mods);
  }

  // The screen box of the nodes' positions; false if one is not on screen.
  static bool Box(MainWindow* w, const std::vector<std::uint64_t>& ids, QRectF* box) {
    double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
    for (std::uint64_t id : ids) {
      QPointF p;
      if (!w->viewport()->NodeScreenPosition(id, &p)) return false;
      x0 = std::min(x0, p.x());
      y0 = std::min(y0, p.y());
      x1 = std::max(x1, p.x());
      y1 = std::max(y1, p.y());
    }
    *box = QRectF(QPointF(x0, y0), QPointF(x1, y1));
    return true;
  }
  // The nodes are inside the view and fill a good part of it.
  static void ExpectFramed(MainWindow* w, const std::vector<std::uint64_t>& ids) {
    QRectF box;
    ASSERT_TRUE(Box(w, ids, &box));
    const QRectF view(QPointF(0, 0), QSizeF(w->viewport()->size()));
    EXPECT_TRUE(view.contains(box.topLeft()) && view.contains(box.bottomRight())) << "box " << box.left() << "," << box.top() << " "
                                    << box.width() << "x" << box.height();
    EXPECT_GT(std::max(box.width() / view.width(), box.height() / view.height()), 0.6)
        << box.width() << " x " << box.height() << " in " << view.width() << " x "
        << view.height();
  }

  // Runs the desktop's screenshot mode on `doc` with `extra` options.
  QImage Screenshot(const std::string& doc, const QStringList& extra, int* exit_code = nullptr,
                    QString* output = nullptr) {
    QString png = dir_.filePath(QStringLiteral("shot-%1.png").arg(++shots_));
    QProcess p;
    p.setProcessChannelMode(QProcess::MergedChannels);
    QStringList args = {QStringLiteral("--server"),
                        QString::fromStdString(DesktopFixture::server()->address()),
                        QStringLiteral("--document"),
                        QString::fromStdString(doc),
                        QStringLiteral("--screenshot"),
                        png,
                        QStringLiteral("--size"),
                        QStringLiteral("800x600")};
    p.start(QStringLiteral(SKELETONLAB_DESKTOP_BINARY), args + extra);
    EXPECT_TRUE(p.waitForFinished(60000));
    if (exit_code) *exit_code = p.exitCode();
    QString out = QString::fromLocal8Bit(p.readAll());
    if (output) *output = out;
    if (!exit_code) {
      EXPECT_EQ(p.exitCode(), 0) << out.toStdString();
    }
    return QImage(png);
  }

  void Select(const std::string& doc, const std::vector<std::uint64_t>& nodes) {
    v1::SetSelectionRequest req;
    req.set_document(doc);
    req.set_mode(v1::SetSelectionRequest::REPLACE);
    for (std::uint64_t n : nodes) req.add_nodes(n);
    auto r = client_->SetSelection(req);
    ASSERT_TRUE(r.ok()) << r.error().ToString();
  }

  std::shared_ptr<client::Client> client_;
  QTemporaryDir dir_;
  int shots_ = 0;
};

// A chain along x: nodes first..first+count-1, `spacing` apart, at height y.
void Chain(v1::Skeleton* s, std::uint64_t first, int count, double spacing, double y,
           double radius) {
  for (int i = 0; i < count; ++i) {
    v1::Node* n = s->add_nodes();
    n->set_id(first + i);
    n->mutable_position()->set_x(i * spacing);
    n->mutable_position()->set_y(y);
    n->set_radius(radius);
    if (i > 0) {
      v1::Link* l = s->add_links();
      l->set_a(first + i - 1);
      l->set_b(first + i);
    }
  }
}

TEST_F(DesktopViewTest, FocusFramesTheGivenNodes) {
  const std::string doc = DesktopFixture::CreateDocument(Star(), "star");
  auto w = DesktopFixture::OpenWindow(doc);
  // The right arm is a third of the fitted view; framed, it fills it.
  auto ids = ParseNodeList(QStringLiteral("4-6"));
  ASSERT_TRUE(ids.has_value());
  QRectF fitted;
  ASSERT_TRUE(Box(w.get(), *ids, &fitted));
  EXPECT_LT(fitted.width() / w->viewport()->width(), 0.5);
  ASSERT_TRUE(w->viewport()->FrameNodes(*ids));
  ExpectFramed(w.get(), *ids);
  // Ids the document does not have change nothing.
  const double d = w->viewport()->camera().distance();
  EXPECT_FALSE(w->viewport()->FrameNodes({100, 200}));
  EXPECT_EQ(w->viewport()->camera().distance(), d);

  // The screenshot mode: node 6 (a leaf, green) in view, the branching node
  // 0 (red) beside the arm out of it.
  QImage img = Screenshot(doc, {QStringLiteral("--focus"), QStringLiteral("4-6")});
  ASSERT_FALSE(img.isNull());
  KindPixels k = CountKindPixels(img);
  EXPECT_GT(k.green, 20);
  EXPECT_LT(k.red, 5);
  // Unknown nodes: a message and exit status 1.
  int code = 0;
  QString out;
  Screenshot(doc, {QStringLiteral("--focus"), QStringLiteral("500-510")}, &code, &out);
  EXPECT_EQ(code, 1);
  EXPECT_TRUE(out.contains(QStringLiteral("none of those nodes"))) << out.toStdString();
}

TEST_F(DesktopViewTest, ZoomMultipliesTheFramedViewsZoom) {
  const std::string doc = DesktopFixture::CreateDocument(Star(), "star");
  auto w = DesktopFixture::OpenWindow(doc);
  auto span = [&] {
    QPointF a, b;
    EXPECT_TRUE(w->viewport()->NodeScreenPosition(4, &a));
    EXPECT_TRUE(w->viewport()->NodeScreenPosition(6, &b));
    return std::hypot(a.x() - b.x(), a.y() - b.y());
  };
  const double fitted = span();
  w->viewport()->ZoomBy(2);
  EXPECT_NEAR(span() / fitted, 2, 0.02);
  // + and - step by 1.25.
  Key(w.get(), Qt::Key_Minus);
  EXPECT_NEAR(span() / fitted, 2 / 1.25, 0.02);
  Key(w.get(), Qt::Key_Plus);
  EXPECT_NEAR(span() / fitted, 2, 0.02);

  // --zoom 0.5 after --focus 4-6: twice as far, the branching node 0 beside
  // the arm comes into view.
  QImage img = Screenshot(doc, {QStringLiteral("--focus"), QStringLiteral("4-6"),
                                QStringLiteral("--zoom"), QStringLiteral("0.5")});
  ASSERT_FALSE(img.isNull());
  EXPECT_GT(CountKindPixels(img).red, 20);
  int code = 0;
  Screenshot(doc, {QStringLiteral("--zoom"), QStringLiteral("0")}, &code);
  EXPECT_EQ(code, 2);
}

TEST_F(DesktopViewTest, FrameSelectionFramesTheSelectedNodes) {
  const std::string doc = DesktopFixture::CreateDocument(Star(), "star");
  auto w = DesktopFixture::OpenWindow(doc);
  Select(doc, {7, 8, 9});
  ASSERT_TRUE(WaitFor([&] { return w->model()->selection().nodes.size() == 3; }));
  Key(w.get(), Qt::Key_F, Qt::ShiftModifier);
  ExpectFramed(w.get(), {7, 8, 9});
  // F fits the whole document again.
  Key(w.get(), Qt::Key_F);
  QRectF all;
  ASSERT_TRUE(Box(w.get(), {3, 6, 9, 11}, &all));
  EXPECT_LT(all.width(), w->viewport()->width());

  // --frame-selection in the screenshot mode (the same user's selection):
  // leaf 9 in view, the branching node 0 out of it.
  QImage img = Screenshot(doc, {QStringLiteral("--frame-selection")});
  ASSERT_FALSE(img.isNull());
  KindPixels k = CountKindPixels(img);
  EXPECT_GT(k.green, 20);
  EXPECT_LT(k.red, 5);
}

TEST_F(DesktopViewTest, FitLeavesAFarOutlierOutInsteadOfMakingTheRestAClump) {
  // A 200-node chain 199 long, and one stray node a hundred lengths away.
  v1::Skeleton s;
  Chain(&s, 1, 200, 1.0, 0, 0.2);
  v1::Node* stray = s.add_nodes();
  stray->set_id(1000);
  stray->mutable_position()->set_x(20000);
  stray->mutable_position()->set_y(-15000);
  stray->set_radius(0.2);
  s.set_next_id(1001);
  const std::string doc = DesktopFixture::CreateDocument(s, "chain and stray node");
  auto w = DesktopFixture::OpenWindow(doc);
  ExpectFramed(w.get(), {1, 100, 200});
  QPointF p;
  EXPECT_FALSE(w->viewport()->NodeScreenPosition(1000, &p) &&
               QRectF(QPointF(0, 0), QSizeF(w->viewport()->size())).contains(p));
  // F says what it left out.
  Key(w.get(), Qt::Key_F);
  EXPECT_TRUE(w->messages()->text().contains(QStringLiteral("1 far outlying node")))
      << w->messages()->text().toStdString();
  // Every node framed on request: Ctrl+A, Shift+F.
  Key(w.get(), Qt::Key_A, Qt::ControlModifier);
  ASSERT_TRUE(WaitFor([&] { return w->model()->selection().nodes.size() == 201; }));
  Key(w.get(), Qt::Key_F, Qt::ShiftModifier);
  QRectF box;
  ASSERT_TRUE(Box(w.get(), {1, 200, 1000}, &box));
  const QRectF view(QPointF(0, 0), QSizeF(w->viewport()->size()));
  EXPECT_TRUE(view.contains(box.topLeft()) && view.contains(box.bottomRight()));
}

// The width of the marker of a chain's right end (its link goes left): the
// non-background pixels of the half disc right of its centre.
double MarkerWidth(const QImage& img, QPointF center) {
  const QColor bg(236, 239, 243);
  QImage rgb = img.convertToFormat(QImage::Format_RGB32);
  const double dpr = img.devicePixelRatio();
  const double cx = center.x() * dpr, cy = center.y() * dpr;
  int n = 0;
  for (int y = int(cy - 20); y <= int(cy + 20); ++y)
    for (int x = int(std::floor(cx)) + 1; x <= int(cx + 20); ++x) {
      if (x < 0 || y < 0 || x >= rgb.width() || y >= rgb.height()) continue;
      QColor c(rgb.pixel(x, y));
      if (std::abs(c.red() - bg.red()) + std::abs(c.green() - bg.green()) +
              std::abs(c.blue() - bg.blue()) >
          40)
        ++n;
    }
  // Half a disc of diameter D covers pi D^2 / 8 pixels.
  return std::sqrt(8.0 * n / 3.14159265) / dpr;
}

TEST_F(DesktopViewTest, NodeMarkersKeepAMinimumAndAMaximumPixelSize) {
  // Three chains 100 long: radii a thousandth of a pixel, and a hundred
  // times the view.
  v1::Skeleton s;
  Chain(&s, 1, 2, 100, 0, 0.001);
  Chain(&s, 3, 2, 100, 40, 300);
  s.set_next_id(5);
  const std::string doc = DesktopFixture::CreateDocument(s, "tiny and huge radii");
  auto w = DesktopFixture::OpenWindow(doc);
  const Renderer::Options& o = w->viewport()->options();
  QImage img = w->viewport()->Grab();
  QPointF tiny, huge;
  ASSERT_TRUE(w->viewport()->NodeScreenPosition(2, &tiny));
  ASSERT_TRUE(w->viewport()->NodeScreenPosition(4, &huge));
  const double tiny_width = MarkerWidth(img, tiny), huge_width = MarkerWidth(img, huge);
  // Tiny radii: still a dot of the minimum size (not a pixel, not the same
  // marker as a huge radius).
  EXPECT_GE(tiny_width, o.node_min_pixels - 1.5);
  EXPECT_LE(tiny_width, o.node_min_pixels + 1.5);
  // Huge radii: the maximum, never a blob.
  EXPECT_GE(huge_width, o.node_max_pixels - 2.5);
  EXPECT_LE(huge_width, o.node_max_pixels + 1.5);
  EXPECT_GT(huge_width, tiny_width + 3);
  // Closer, the tiny node keeps its minimum (its ball is still far below a
  // pixel).
  w->viewport()->ZoomBy(4);
  img = w->viewport()->Grab();
  ASSERT_TRUE(w->viewport()->NodeScreenPosition(2, &tiny));
  EXPECT_NEAR(MarkerWidth(img, tiny), o.node_min_pixels, 1.5);
}

TEST_F(DesktopViewTest, CrowdedJointsLeaveTheirLinksDrawn) {
  // 400 nodes a unit apart: at the fit a link is about two pixels, the
  // joints are left to their links, which still join every node.
  v1::Skeleton s;
  Chain(&s, 1, 400, 1.0, 0, 0.01);
  s.set_next_id(401);
  const std::string doc = DesktopFixture::CreateDocument(s, "crowded chain");
  auto w = DesktopFixture::OpenWindow(doc);
  QImage img = w->viewport()->Grab().convertToFormat(QImage::Format_RGB32);
  QPointF a, b;
  ASSERT_TRUE(w->viewport()->NodeScreenPosition(1, &a));
  ASSERT_TRUE(w->viewport()->NodeScreenPosition(400, &b));
  ASSERT_LT(std::abs(b.x() - a.x()) / 400, 3.0) << "not crowded";
  const double dpr = img.devicePixelRatio();
  auto dark = [](QRgb c) { return qRed(c) < 150 && qGreen(c) < 150 && qBlue(c) < 160; };
  // Along the chain: the link's dark line in every sampled column.
  int columns = 0, drawn = 0;
  for (double t = 0.05; t <= 0.95; t += 0.01) {
    QPointF p = a + (b - a) * t;
    ++columns;
    for (int dy = -2; dy <= 2; ++dy)
      if (dark(img.pixel(int(p.x() * dpr), int(p.y() * dpr) + dy))) {
        ++drawn;
        break;
      }
  }
  EXPECT_GT(double(drawn) / columns, 0.95) << drawn << " of " << columns;
  // Away from it (and from the axis triad, bottom left), nothing: no link
  // runs off to where a hidden joint would be.
  int stray = 0;
  const double y = a.y() * dpr;
  for (int py = 0; py < img.height(); ++py) {
    if (std::abs(py - y) < 12 * dpr) continue;
    for (int px = 0; px < img.width(); ++px) {
      if (px < 90 * dpr && py > img.height() - 90 * dpr) continue;
      if (dark(img.pixel(px, py))) ++stray;
    }
  }
  EXPECT_LT(stray, 20);
}

// A closed tube along x, `radius` thick, from 0 to `length`, as OFF.
QByteArray TubeOff(double length, double radius, int segments) {
  const int sides = 6;
  QByteArray off = "OFF\n";
  const int vertices = (segments + 1) * sides + 2;
  const int faces = segments * sides * 2 + 2 * sides;
  off += QByteArray::number(vertices) + " " + QByteArray::number(faces) + " 0\n";
  for (int i = 0; i <= segments; ++i)
    for (int k = 0; k < sides; ++k) {
      double a = 2 * 3.14159265358979 * k / sides;
      off += QByteArray::number(length * i / segments, 'g', 10) + " " +
             QByteArray::number(radius * std::cos(a), 'g', 10) + " " +
             QByteArray::number(radius * std::sin(a), 'g', 10) + "\n";
    }
  off += "0 0 0\n" + QByteArray::number(length, 'g', 10) + " 0 0\n";
  auto v = [&](int i, int k) { return QByteArray::number(i * sides + (k % sides)); };
  for (int i = 0; i < segments; ++i)
    for (int k = 0; k < sides; ++k) {
      off += "3 " + v(i, k) + " " + v(i + 1, k) + " " + v(i + 1, k + 1) + "\n";
      off += "3 " + v(i, k) + " " + v(i + 1, k + 1) + " " + v(i, k + 1) + "\n";
    }
  const int c0 = (segments + 1) * sides, c1 = c0 + 1;
  for (int k = 0; k < sides; ++k) {
    off += "3 " + QByteArray::number(c0) + " " + v(0, k + 1) + " " + v(0, k) + "\n";
    off += "3 " + QByteArray::number(c1) + " " + v(segments, k) + " " + v(segments, k + 1) +
           "\n";
  }
  return off;
}

TEST_F(DesktopViewTest, AMeshThinnerThanAPixelIsOutlined) {
  // A skeleton along a tube 0.3 thick and 100 long: at the fit the tube is
  // a third of a pixel on screen.
  v1::Skeleton s;
  Chain(&s, 1, 11, 10, 0, 0.15);
  s.set_next_id(12);
  const std::string doc = DesktopFixture::CreateDocument(s, "thin tube");
  QString off = dir_.filePath(QStringLiteral("tube.off"));
  {
    QFile f(off);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(TubeOff(100, 0.15, 40));
  }
  auto up = client_->UploadMeshFile(off.toStdString());
  ASSERT_TRUE(up.ok()) << up.error().ToString();
  v1::AttachMeshRequest attach;
  attach.set_document(doc);
  attach.set_mesh(up->id());
  ASSERT_TRUE(client_->AttachMesh(attach).ok());
  auto w = DesktopFixture::OpenWindow(doc);
  ASSERT_TRUE(w->model()->mesh() != nullptr);
  QImage img = w->viewport()->Grab().convertToFormat(QImage::Format_RGB32);
  QPointF a, b;
  ASSERT_TRUE(w->viewport()->NodeScreenPosition(1, &a));
  ASSERT_TRUE(w->viewport()->NodeScreenPosition(11, &b));
  // Along the tube, away from the node markers: the mesh's colour (bluish,
  // darker than the background) just above or below the skeleton's line.
  auto mesh_colour = [](QRgb c) {
    return qBlue(c) > qRed(c) + 25 && qRed(c) < 200 && qBlue(c) < 235;
  };
  int columns = 0, seen = 0;
  const double dpr = img.devicePixelRatio();
  for (int i = 0; i < 10; ++i)
    for (double t = 0.3; t <= 0.7; t += 0.1) {
      QPointF p = a + (b - a) * ((i + t) / 10.0);
      const int x = int(p.x() * dpr), y = int(p.y() * dpr);
      ++columns;
      bool found = false;
      for (int dy = 2; dy <= 4 && !found; ++dy)
        for (int sign : {-1, 1})
          if (y + sign * dy >= 0 && y + sign * dy < img.height() &&
              mesh_colour(img.pixel(x, y + sign * dy)))
            found = true;
      seen += found ? 1 : 0;
    }
  EXPECT_GT(double(seen) / columns, 0.9) << seen << " of " << columns;
  // Without the outline it is nearly invisible there.
  Renderer::Options o = w->viewport()->options();
  o.mesh_outline = false;
  w->viewport()->SetOptions(o);
  img = w->viewport()->Grab().convertToFormat(QImage::Format_RGB32);
  int faint = 0;
  for (int i = 0; i < 10; ++i)
    for (double t = 0.3; t <= 0.7; t += 0.1) {
      QPointF p = a + (b - a) * ((i + t) / 10.0);
      const int x = int(p.x() * dpr), y = int(p.y() * dpr);
      for (int sign : {-1, 1})
        if (mesh_colour(img.pixel(x, y + sign * 3))) {
          ++faint;
          break;
        }
    }
  EXPECT_LT(faint, seen);
}

// The hemibrain neuron of tests/data with its open, non-manifold mesh: the
// fit frames all of it tightly (not a clump in the middle), and Check (Alt+C)
// says that inside and outside are not defined, with the distances to the
// surface the server measured.
TEST_F(DesktopViewTest, TheHemibrainNeuronWithItsOpenMesh) {
  const std::string data = SKELETONLAB_TEST_DATA_DIR;
  v1::ImportHeader header;
  header.set_file_name("hemibrain_1734350788.swc");
  auto imported = client_->ImportFile(data + "/skeletons/hemibrain_1734350788.swc", header);
  ASSERT_TRUE(imported.ok()) << imported.error().ToString();
  const std::string doc = imported->document().id();
  auto up = client_->UploadMeshFile(data + "/meshes/hemibrain_1734350788.ply");
  ASSERT_TRUE(up.ok()) << up.error().ToString();
  EXPECT_FALSE(up->closed());
  v1::AttachMeshRequest attach;
  attach.set_document(doc);
  attach.set_mesh(up->id());
  ASSERT_TRUE(client_->AttachMesh(attach).ok());
  auto w = DesktopFixture::OpenWindow(doc);
  ASSERT_EQ(w->model()->mirror().node_count(), 4465u);
  ASSERT_NE(w->model()->mesh(), nullptr);
  // The soma (4177), the far end of the axon's arbor and the dendrites all
  // in view, the whole filling it.
  double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
  const DocumentMirror& m = w->model()->mirror();
  const QRectF view(QPointF(0, 0), QSizeF(w->viewport()->size()));
  int outside = 0;
  for (std::uint64_t id : m.slot_ids()) {
    if (!m.Has(id)) continue;
    QPointF p;
    ASSERT_TRUE(w->viewport()->NodeScreenPosition(id, &p));
    if (!view.contains(p)) ++outside;
    x0 = std::min(x0, p.x());
    y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x());
    y1 = std::max(y1, p.y());
  }
  EXPECT_EQ(outside, 0);
  EXPECT_GT(std::max((x1 - x0) / view.width(), (y1 - y0) / view.height()), 0.85);

  Key(w.get(), Qt::Key_C, Qt::AltModifier);
  CheckDialog* d = nullptr;
  ASSERT_TRUE(WaitFor(
      [&] {
        for (CheckDialog* c : w->findChildren<CheckDialog*>(QStringLiteral("dialog.check")))
          if (c->isVisible()) d = c;
        return d != nullptr;
      },
      60000));
  const QString t = d->text();
  EXPECT_TRUE(t.contains(QStringLiteral("the mesh is open: inside/outside is not defined")))
      << t.toStdString();
  EXPECT_FALSE(t.contains(QStringLiteral("no mesh"))) << t.toStdString();
  EXPECT_TRUE(t.contains(QStringLiteral("(node "))) << t.toStdString();
}

}  // namespace
}  // namespace skeletonlab::desktop::testing
