// Helpers of the desktop tests: a server process shared by a suite, a
// client for checking the server's side, documents made for the tests, and
// waiting while the Qt event loop runs.
#pragma once

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QImage>
#include <QThread>
#include <functional>
#include <memory>
#include <string>

#include "client/cpp/client.h"
#include "client/desktop/view/main_window.h"
#include "server_process.h"

namespace skeletonlab::desktop::testing {

namespace v1 = ::skeletonlab::v1;

// Runs the event loop until `done` holds or `ms` pass; returns done().
bool WaitFor(const std::function<bool()>& done, int ms = 10000);

// A star: branching node 0 at the origin with four arms in the z = 0 plane:
//   up     1 (articulation), 2, 3 (leaf)
//   right  4, 5, 6 (leaf)          left  7, 8, 9 (leaf)
//   down   10, 11 (leaf)
// Radii 0.15. Seen from the front every kind is on screen.
v1::Skeleton Star();

// The server's current skeleton of a document (FULL view).
v1::GetDocumentResponse Fetch(client::Client& c, const std::string& document);
// Node ids of a fetched skeleton, and whether a link exists.
bool HasNode(const v1::Skeleton& s, std::uint64_t id);
bool HasLink(const v1::Skeleton& s, std::uint64_t a, std::uint64_t b);
const v1::Node* FindNode(const v1::Skeleton& s, std::uint64_t id);

// Counts pixels per node-kind colour (by hue: red, green, blue, neutral grey
// of joints, distinct from the background and the darker links).
struct KindPixels {
  int red = 0, green = 0, blue = 0, neutral = 0;
};
KindPixels CountKindPixels(const QImage& image);

// Pixels of `image` within `radius` (widget pixels) of `center` (a widget
// position, e.g. NodeScreenPosition's) for which `match` holds.
int CountNear(const QImage& image, QPointF center, double radius,
              const std::function<bool(QColor)>& match);
// The drawn colour classes of the SWC types the tests use (renderer.cc's
// TypeColor, shaded): the soma's charcoal, the axon's red, the basal
// dendrite's blue.
bool IsSomaColour(QColor c);
bool IsAxonColour(QColor c);
bool IsBasalColour(QColor c);

// Sets the SWC type of nodes on the server.
void SetTypes(client::Client& c, const std::string& document,
              const std::vector<std::uint64_t>& nodes, std::uint32_t type);

class DesktopFixture {
 public:
  static void StartServer();
  static void StopServer();
  static skeletonlab::testing::ServerProcess* server() { return server_; }

  static std::shared_ptr<client::Client> Client(const std::string& user = "");
  static std::string CreateDocument(const v1::Skeleton& skeleton, const std::string& name);

  // A shown window connected as `user` with `document` open and drawn.
  static std::unique_ptr<MainWindow> OpenWindow(const std::string& document,
                                                const std::string& user = "");

 private:
  static skeletonlab::testing::ServerProcess* server_;
};

}  // namespace skeletonlab::desktop::testing
