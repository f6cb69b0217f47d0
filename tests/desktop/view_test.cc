// The view's parts that need no server and no OpenGL (Qt's offscreen
// platform): the camera's framing (every point inside the view and filling
// it, far outliers left out, zoom), the node lists of --focus, the size of
// node markers between their minimum and maximum, the quality report's text
// with a closed mesh, an open one and none, and the progress bar of long
// operations (following the fraction, busy while it is unknown).
#include <gtest/gtest.h>

#include <QApplication>
#include <QProgressBar>
#include <cmath>
#include <random>

#include "client/desktop/model/session.h"
#include "client/desktop/tools/node_list.h"
#include "client/desktop/view/camera.h"
#include "client/desktop/view/dialogs.h"
#include "client/desktop/view/panels.h"
#include "client/desktop/view/renderer.h"

namespace skeletonlab::desktop {
namespace {

namespace v1 = ::skeletonlab::v1;

// The screen box of the points' projections; false if one is behind the eye.
bool ScreenBox(const Camera& c, const std::vector<QVector3D>& points, QRectF* box,
               std::size_t count = SIZE_MAX) {
  double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
  for (std::size_t i = 0; i < std::min(count, points.size()); ++i) {
    double depth = 0;
    QPointF p = c.Project(points[i], &depth);
    if (depth <= 0) return false;
    x0 = std::min(x0, p.x());
    y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x());
    y1 = std::max(y1, p.y());
  }
  *box = QRectF(QPointF(x0, y0), QPointF(x1, y1));
  return true;
}

// A neuron-like cloud: a dense arbor near the origin and a long thin axon
// far along a diagonal, deep in z too.
std::vector<QVector3D> Neuron() {
  std::mt19937 rng(7);
  std::normal_distribution<float> g(0, 1);
  std::vector<QVector3D> p;
  for (int i = 0; i < 600; ++i) p.emplace_back(g(rng) * 30, g(rng) * 30, g(rng) * 30);
  for (int i = 0; i < 400; ++i) p.emplace_back(i * 5.0f, i * 3.0f, i * -4.0f);
  return p;
}

TEST(CameraFrameTest, EveryPointFallsInsideTheViewAndFillsIt) {
  for (Camera::Preset preset :
       {Camera::Preset::kFront, Camera::Preset::kSide, Camera::Preset::kTop}) {
    Camera c;
    c.SetViewport(QSize(900, 600));
    c.SetPreset(preset);
    c.Orbit(40, -25);  // an oblique direction
    std::vector<QVector3D> p = Neuron();
    EXPECT_EQ(c.Frame(p, Camera::FrameOptions{}), 0u);
    QRectF box;
    ASSERT_TRUE(ScreenBox(c, p, &box));
    EXPECT_GE(box.left(), 0);
    EXPECT_GE(box.top(), 0);
    EXPECT_LE(box.right(), 900);
    EXPECT_LE(box.bottom(), 600);
    // Tight: one side of the view is nearly filled (the margin is 5 %).
    EXPECT_GT(std::max(box.width() / 900, box.height() / 600), 0.88)
        << box.width() << " x " << box.height();
    // Centred.
    EXPECT_NEAR(box.center().x(), 450, 900 * 0.06);
    EXPECT_NEAR(box.center().y(), 300, 600 * 0.06);
  }
}

TEST(CameraFrameTest, AFarOutlierIsLeftOutOfTheFitNotTheRest) {
  Camera c;
  c.SetViewport(QSize(800, 800));
  std::vector<QVector3D> p = Neuron();
  const std::size_t bulk = p.size();
  p.emplace_back(1e5f, -2e5f, 0);  // one stray node, a hundred times farther
  Camera::FrameOptions o;
  o.robust = true;
  std::vector<char> kept;
  EXPECT_EQ(c.Frame(p, o, &kept), 1u);
  ASSERT_EQ(kept.size(), p.size());
  EXPECT_EQ(kept.back(), 0);
  QRectF box;
  ASSERT_TRUE(ScreenBox(c, p, &box, bulk));
  EXPECT_GT(std::max(box.width(), box.height()) / 800, 0.85);
  // Without robustness the outlier is framed and the rest is a clump.
  Camera all;
  all.SetViewport(QSize(800, 800));
  EXPECT_EQ(all.Frame(p, Camera::FrameOptions{}), 0u);
  ASSERT_TRUE(ScreenBox(all, p, &box, bulk));
  EXPECT_LT(std::max(box.width(), box.height()) / 800, 0.1);
  // A long axon is no outlier: every point stays in the fit.
  Camera axon;
  axon.SetViewport(QSize(800, 800));
  EXPECT_EQ(axon.Frame(Neuron(), o), 0u);
}

TEST(CameraFrameTest, OnePointIsFramedWithTheSmallestExtentAsked) {
  Camera c;
  c.SetViewport(QSize(800, 600));
  Camera::FrameOptions o;
  o.min_half_extent = 2;
  c.Frame({QVector3D(5, 5, 5)}, o);
  EXPECT_NEAR(c.target().x(), 5, 1e-4);
  // Half the view's height is 2 units (over the margin) at the target.
  EXPECT_NEAR(c.WorldPerPixel(c.distance()) * 300, 2 / 0.95, 0.01);
}

TEST(CameraFrameTest, ZoomByMultipliesTheZoom) {
  Camera c;
  c.SetViewport(QSize(800, 600));
  c.SetScene({-10, -10, -10}, {10, 10, 10});
  std::vector<QVector3D> p = {QVector3D(-3, 0, 0), QVector3D(3, 0, 0)};
  c.Frame(p, Camera::FrameOptions{});
  const double before = c.Project(p[1]).x() - c.Project(p[0]).x();
  c.ZoomBy(2);
  EXPECT_NEAR((c.Project(p[1]).x() - c.Project(p[0]).x()) / before, 2, 1e-3);
  c.ZoomBy(0.25);
  EXPECT_NEAR((c.Project(p[1]).x() - c.Project(p[0]).x()) / before, 0.5, 1e-3);
  const double d = c.distance();
  c.ZoomBy(0);  // ignored
  c.ZoomBy(-1);
  EXPECT_EQ(c.distance(), d);
}

TEST(NodeListTest, IdsAndRangesInOrderWithoutRepeats) {
  using Ids = std::vector<std::uint64_t>;
  EXPECT_EQ(ParseNodeList(QStringLiteral("7")), Ids{7});
  EXPECT_EQ(ParseNodeList(QStringLiteral("12,40-43 5, 41")), (Ids{12, 40, 41, 42, 43, 5}));
  EXPECT_EQ(ParseNodeList(QStringLiteral("3-3")), Ids{3});
  QString error;
  EXPECT_EQ(ParseNodeList(QStringLiteral("9-4"), &error), std::nullopt);
  EXPECT_TRUE(error.contains(QStringLiteral("9-4"))) << error.toStdString();
  EXPECT_EQ(ParseNodeList(QStringLiteral("1,x"), &error), std::nullopt);
  EXPECT_TRUE(error.contains(QStringLiteral("\"x\""))) << error.toStdString();
  EXPECT_EQ(ParseNodeList(QStringLiteral("-3"), &error), std::nullopt);
  EXPECT_EQ(ParseNodeList(QStringLiteral(" , "), &error), std::nullopt);
  EXPECT_EQ(ParseNodeList(QStringLiteral("0-99999999999"), &error), std::nullopt);
}

// A node's marker is its ball's width on screen, kept between the minimum
// and the maximum, and never wider than the typical link there.
TEST(MarkerSizeTest, BetweenTheMinimumAndTheMaximumAndTheSpacing) {
  Renderer::Options o;
  // A neuron: radii and links a pixel or less on screen; still a dot (its
  // crowded joints are left to their links).
  EXPECT_EQ(Renderer::MarkerPixels(0.3f, 1.2f, false, o), o.node_min_pixels);
  EXPECT_EQ(Renderer::MarkerPixels(0.3f, 1.2f, true, o), 0);
  EXPECT_GE(Renderer::MarkerPixels(0.3f, 0, true, o), o.joint_min_pixels);
  EXPECT_GE(Renderer::MarkerPixels(0.3f, 20, true, o), o.joint_min_pixels);
  EXPECT_GE(o.node_min_pixels, 4.0f);
  EXPECT_GE(o.joint_min_pixels, 2.0f);
  // Huge radii: the largest marker, not a blob.
  EXPECT_EQ(Renderer::MarkerPixels(900, 0, false, o), o.node_max_pixels);
  EXPECT_LE(o.node_max_pixels, 16.0f);
  // In between, the ball's width.
  EXPECT_FLOAT_EQ(Renderer::MarkerPixels(8, 100, false, o), 8);
  // Crowded: ends and branchings no wider than 1.5 links, joints than
  // most of it (over their minimums).
  EXPECT_FLOAT_EQ(Renderer::MarkerPixels(40, 6, false, o), 6 * o.end_spacing_fill);
  EXPECT_FLOAT_EQ(Renderer::MarkerPixels(40, 6, true, o), 6 * o.joint_spacing_fill);
  EXPECT_EQ(Renderer::MarkerPixels(40, 1, false, o), o.node_min_pixels);
  // Joints are smaller.
  EXPECT_LT(Renderer::MarkerPixels(40, 0, true, o), Renderer::MarkerPixels(40, 0, false, o));
}

v1::CheckReport Report() {
  v1::CheckReport r;
  r.set_revision(3);
  r.set_nodes(50);
  r.set_links(49);
  r.set_centeredness(-1);
  r.set_surface_distance_mean(-1);
  return r;
}

TEST(CheckDialogTest, AnOpenMeshSaysInsideAndOutsideAreNotDefinedAndShowsTheDistances) {
  v1::CheckReport r = Report();
  r.set_has_mesh(false);
  r.set_mesh_attached(true);
  r.set_mesh_closed(false);
  r.set_surface_distance_mean(0.375);
  r.set_surface_distance_max(2.5);
  r.set_farthest_from_surface(17);
  r.set_centeredness(0.125);
  r.set_centeredness_nodes(40);
  r.set_max_centeredness(0.625);
  CheckDialog d(r, nullptr);
  const QString t = d.text();
  EXPECT_TRUE(t.contains(QStringLiteral("the mesh is open: inside/outside is not defined")))
      << t.toStdString();
  EXPECT_FALSE(t.contains(QStringLiteral("no mesh"))) << t.toStdString();
  EXPECT_TRUE(t.contains(QStringLiteral("0.375 / 2.5 (node 17)"))) << t.toStdString();
  EXPECT_TRUE(t.contains(QStringLiteral("0.125 (largest 0.625, over 40 nodes)")))
      << t.toStdString();
  // Its sections did not close anywhere: said so, not "no mesh".
  r.set_centeredness(-1);
  r.set_centeredness_nodes(0);
  CheckDialog none(r, nullptr);
  EXPECT_TRUE(none.text().contains(QStringLiteral("no closed section found")));
  EXPECT_FALSE(none.text().contains(QStringLiteral("no mesh"))) << none.text().toStdString();
}

TEST(CheckDialogTest, AClosedMeshCountsTheNodesOutsideAndNoMeshSaysSo) {
  v1::CheckReport r = Report();
  r.set_has_mesh(true);
  r.set_mesh_attached(true);
  r.set_mesh_closed(true);
  r.set_nodes_outside(4);
  r.set_surface_distance_mean(0.5);
  r.set_surface_distance_max(1);
  r.set_farthest_from_surface(2);
  CheckDialog closed(r, nullptr);
  EXPECT_TRUE(closed.text().contains(QStringLiteral("Nodes outside the mesh\t4")) ||
              closed.text().contains(QStringLiteral("Nodes outside the mesh 4")) ||
              closed.text().contains(QStringLiteral("Nodes outside the mesh\n4")))
      << closed.text().toStdString();
  EXPECT_FALSE(closed.text().contains(QStringLiteral("not defined")));

  CheckDialog nothing(Report(), nullptr);
  const QString t = nothing.text();
  EXPECT_TRUE(t.contains(QStringLiteral("no mesh"))) << t.toStdString();
  EXPECT_FALSE(t.contains(QStringLiteral("not defined")));
  EXPECT_FALSE(t.contains(QStringLiteral("no closed section")));
}

// The bar of a long operation (extract, recenter) moves with the server's
// Progress.fraction, and is a busy indicator (range 0-0) while the fraction
// is -1, also after a known one.
TEST(ProgressPanelTest, TheBarFollowsTheFractionAndIsBusyWhileItIsUnknown) {
  ProgressPanel panel;
  Job job(QStringLiteral("Recenter"));
  panel.Track(&job);
  QProgressBar* bar = panel.findChild<QProgressBar*>();
  ASSERT_NE(bar, nullptr);
  EXPECT_EQ(bar->maximum(), 0);  // busy before the first report
  auto report = [&](double f) {
    job.ReportProgress(f, QStringLiteral("recenter"));
    QCoreApplication::processEvents();
  };
  report(0.25);
  EXPECT_EQ(bar->maximum(), 1000);
  EXPECT_EQ(bar->value(), 250);
  report(0.75);
  EXPECT_EQ(bar->value(), 750);
  report(-1);  // a stage that cannot tell
  EXPECT_EQ(bar->minimum(), 0);
  EXPECT_EQ(bar->maximum(), 0);
  report(1);
  EXPECT_EQ(bar->maximum(), 1000);
  EXPECT_EQ(bar->value(), 1000);
  EXPECT_EQ(panel.active(), 1);
}

}  // namespace
}  // namespace skeletonlab::desktop

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  return RUN_ALL_TESTS();
}
