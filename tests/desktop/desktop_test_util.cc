#include "desktop_test_util.h"

#include <gtest/gtest.h>

#include <QTest>

namespace skeletonlab::desktop::testing {

skeletonlab::testing::ServerProcess* DesktopFixture::server_ = nullptr;

bool WaitFor(const std::function<bool()>& done, int ms) {
  QElapsedTimer t;
  t.start();
  while (!done()) {
    if (t.elapsed() > ms) return false;
    QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
    QThread::msleep(2);
  }
  return true;
}

v1::Skeleton Star() {
  v1::Skeleton s;
  auto node = [&](std::uint64_t id, double x, double y, bool articulation = false) {
    v1::Node* n = s.add_nodes();
    n->set_id(id);
    n->mutable_position()->set_x(x);
    n->mutable_position()->set_y(y);
    n->set_radius(0.15);
    n->set_articulation(articulation);
  };
  auto link = [&](std::uint64_t a, std::uint64_t b) {
    v1::Link* l = s.add_links();
    l->set_a(std::min(a, b));
    l->set_b(std::max(a, b));
  };
  node(0, 0, 0);
  node(1, 0, 1, true);
  node(2, 0, 2);
  node(3, 0, 3);
  node(4, 1, -0.5);
  node(5, 2, -1);
  node(6, 3, -1.5);
  node(7, -1, -0.5);
  node(8, -2, -1);
  node(9, -3, -1.5);
  node(10, 0, -1.2);
  node(11, 0, -2.4);
  for (auto [a, b] : std::initializer_list<std::pair<int, int>>{{0, 1},
                                                                {1, 2},
                                                                {2, 3},
                                                                {0, 4},
                                                                {4, 5},
                                                                {5, 6},
                                                                {0, 7},
                                                                {7, 8},
                                                                {8, 9},
                                                                {0, 10},
                                                                {10, 11}})
    link(a, b);
  s.set_next_id(12);
  return s;
}

v1::GetDocumentResponse Fetch(client::Client& c, const std::string& document) {
  v1::GetDocumentRequest req;
  req.set_id(document);
  req.set_view(v1::FULL);
  auto r = c.GetDocument(req);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().ToString());
  return r.ok() ? *r : v1::GetDocumentResponse();
}

bool HasNode(const v1::Skeleton& s, std::uint64_t id) { return FindNode(s, id) != nullptr; }

const v1::Node* FindNode(const v1::Skeleton& s, std::uint64_t id) {
  for (const v1::Node& n : s.nodes())
    if (n.id() == id) return &n;
  return nullptr;
}

bool HasLink(const v1::Skeleton& s, std::uint64_t a, std::uint64_t b) {
  if (a > b) std::swap(a, b);
  for (const v1::Link& l : s.links())
    if (l.a() == a && l.b() == b) return true;
  return false;
}

KindPixels CountKindPixels(const QImage& image) {
  KindPixels k;
  QImage img = image.convertToFormat(QImage::Format_RGB32);
  // The axis triad (bottom left, drawn in red, green and blue) is not counted.
  const int triad = 90 * image.devicePixelRatio();
  for (int y = 0; y < img.height(); ++y) {
    const QRgb* row = reinterpret_cast<const QRgb*>(img.constScanLine(y));
    for (int x = 0; x < img.width(); ++x) {
      if (x < triad && y >= img.height() - triad) continue;
      int r = qRed(row[x]), g = qGreen(row[x]), b = qBlue(row[x]);
      if (r > 140 && g < 90 && b < 90)
        ++k.red;
      else if (g > 110 && r < 100 && b < 110 && g > r + 40)
        ++k.green;
      else if (b > 140 && r < 100 && g < 150 && b > g + 40)
        ++k.blue;
      else if (std::abs(r - g) < 14 && std::abs(g - b) < 14 && r >= 120 && r <= 205)
        ++k.neutral;
    }
  }
  return k;
}

int CountNear(const QImage& image, QPointF center, double radius,
              const std::function<bool(QColor)>& match) {
  QImage img = image.convertToFormat(QImage::Format_RGB32);
  const double dpr = image.devicePixelRatio();
  const double cx = center.x() * dpr, cy = center.y() * dpr, r = radius * dpr;
  int n = 0;
  for (int y = std::max(0, int(cy - r)); y <= std::min(img.height() - 1, int(cy + r)); ++y)
    for (int x = std::max(0, int(cx - r)); x <= std::min(img.width() - 1, int(cx + r)); ++x)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r && match(QColor(img.pixel(x, y)))) ++n;
  return n;
}

bool IsSomaColour(QColor c) {
  // Charcoal (62, 62, 72), shaded: dark, nearly neutral, a little blue (the
  // shaded grey of undefined nodes and joints is not blue at all).
  int r = c.red(), g = c.green(), b = c.blue();
  return r >= 15 && r <= 115 && std::abs(r - g) <= 12 && b - r >= 4 && b - r <= 30;
}

bool IsAxonColour(QColor c) { return c.red() > 140 && c.green() < 90 && c.blue() < 90; }

bool IsBasalColour(QColor c) {
  return c.blue() > 140 && c.red() < 100 && c.blue() > c.green() + 60;
}

void SetTypes(client::Client& c, const std::string& document,
              const std::vector<std::uint64_t>& nodes, std::uint32_t type) {
  v1::ApplyCommandsRequest req;
  req.set_document(document);
  auto* op = req.add_commands()->mutable_set_type();
  for (std::uint64_t n : nodes) op->add_nodes(n);
  op->set_type(type);
  auto r = c.ApplyCommands(req);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().ToString());
}

void DesktopFixture::StartServer() {
  if (server_) return;
  server_ = new skeletonlab::testing::ServerProcess();
  ASSERT_TRUE(server_->Start()) << server_->log();
}

void DesktopFixture::StopServer() {
  delete server_;
  server_ = nullptr;
}

std::shared_ptr<client::Client> DesktopFixture::Client(const std::string& user) {
  client::ConnectionOptions o;
  o.address = server_->address();
  o.user = user;
  auto c = client::Connection::Open(o);
  EXPECT_TRUE(c.ok());
  return std::make_shared<client::Client>(*c);
}

std::string DesktopFixture::CreateDocument(const v1::Skeleton& skeleton, const std::string& name) {
  auto c = Client();
  v1::CreateDocumentRequest req;
  req.set_name(name);
  *req.mutable_skeleton() = skeleton;
  auto d = c->CreateDocument(req);
  EXPECT_TRUE(d.ok()) << (d.ok() ? "" : d.error().ToString());
  return d.ok() ? d->id() : std::string();
}

std::unique_ptr<MainWindow> DesktopFixture::OpenWindow(const std::string& document,
                                                       const std::string& user) {
  client::ConnectionOptions o;
  o.address = server_->address();
  o.user = user;
  auto w = std::make_unique<MainWindow>(o);
  w->resize(1000, 760);
  w->show();
  EXPECT_TRUE(QTest::qWaitForWindowExposed(w.get()));
  EXPECT_TRUE(w->Connect());
  w->OpenDocument(QString::fromStdString(document));
  EXPECT_TRUE(WaitFor([&] { return w->IsReady(); }, 20000)) << "the document did not load";
  // The caller's user name is known once the first selection read answered.
  EXPECT_TRUE(WaitFor([&] { return !w->session()->user().isEmpty(); }));
  w->viewport()->SetPreset(Camera::Preset::kFront);
  QCoreApplication::processEvents();
  return w;
}

}  // namespace skeletonlab::desktop::testing
