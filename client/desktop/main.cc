// skeletonlab-desktop: the Qt5 editor of SkeletonLab documents.
#include <QAction>
#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QPainter>
#include <QPixmap>
#include <QSurfaceFormat>
#include <QTimer>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "client/desktop/model/review_marks.h"
#include "client/desktop/tools/node_list.h"
#include "client/desktop/view/dialogs.h"
#include "client/desktop/view/main_window.h"

namespace {

const char kUsage[] = R"(usage: skeletonlab-desktop [options]

The SkeletonLab desktop editor: renders a document of a skeletonlab-server and
sends your edits to it.

options:
  --server ADDR        host:port or unix:PATH (default $SKELETONLAB_SERVER, else
                       127.0.0.1:50051)
  --token T            access token (default $SKELETONLAB_TOKEN)
  --user NAME          act as NAME on a server without authentication
  --tls                use TLS (with --tls-ca, --tls-cert, --tls-key PEM files)
  --tls-ca FILE, --tls-cert FILE, --tls-key FILE
  --document ID        open this document (otherwise the open dialog is shown)
  --screenshot FILE    render the document once at the fit view, write the
                       picture as PNG and exit
  --window-screenshot FILE
                       the same, of the whole window
  --view NAME          front, side or top (default front)
  --focus NODES        frame these nodes instead of the whole document: ids
                       and ranges, e.g. 12,40-60
  --frame-selection    frame your selection in the document (with --focus:
                       both)
  --zoom F             then multiply the zoom by F (2: twice as close)
  --balls              show the nodes' balls
  --colour-by kind|type
                       colour nodes by kind (default) or by SWC type, with
                       the legend of the types (also --color-by)
  --review             start in review mode: review marks in each reviewer's
                       colour, stale ones dashed, the coverage in the status
                       bar (for screenshots too)
  --no-mesh            hide the mesh
  --wireframe          draw the mesh as a wireframe
  --no-outline         no outline under the shaded mesh
  --measure-fps SECONDS
                       render continuously (orbiting) for SECONDS, print the
                       frame rate and exit
  --size WxH           window size (default 1280x820)
  --samples N          multisampling (default 4, or 0 on a software renderer
                       such as llvmpipe, where it halves the frame rate)
  --shortcuts          print the shortcut table (Markdown) and exit
  --help               this text
)";

struct Args {
  skeletonlab::client::ConnectionOptions connection;
  QString document, screenshot, window_screenshot, view = QStringLiteral("front");
  bool balls = false, no_mesh = false, wireframe = false, shortcuts = false;
  bool color_by_type = false, no_outline = false, review = false;
  std::vector<std::uint64_t> focus;
  bool frame_selection = false;
  double zoom = 1;
  double measure_seconds = 0;
  int width = 1280, height = 820, samples = -1;  // -1: chosen by the renderer
};

int ParseArgs(int argc, char** argv, Args* a) {
  a->connection = skeletonlab::client::ConnectionOptions::FromEnvironment();
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    auto value = [&](const char* name) -> const char* {
      std::string prefix = std::string(name) + "=";
      if (arg.rfind(prefix, 0) == 0) return argv[i] + prefix.size();
      if (arg == name && i + 1 < argc) return argv[++i];
      return nullptr;
    };
    auto is = [&](const char* name) {
      return arg == name || arg.rfind(std::string(name) + "=", 0) == 0;
    };
    const char* v = nullptr;
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (is("--server")) {
      if (!(v = value("--server"))) return 2;
      a->connection.address = v;
    } else if (is("--token")) {
      if (!(v = value("--token"))) return 2;
      a->connection.token = v;
    } else if (is("--user")) {
      if (!(v = value("--user"))) return 2;
      a->connection.user = v;
    } else if (arg == "--tls") {
      a->connection.tls.enabled = true;
    } else if (is("--tls-ca")) {
      if (!(v = value("--tls-ca"))) return 2;
      a->connection.tls.enabled = true;
      a->connection.tls.ca_file = v;
    } else if (is("--tls-cert")) {
      if (!(v = value("--tls-cert"))) return 2;
      a->connection.tls.enabled = true;
      a->connection.tls.cert_file = v;
    } else if (is("--tls-key")) {
      if (!(v = value("--tls-key"))) return 2;
      a->connection.tls.enabled = true;
      a->connection.tls.key_file = v;
    } else if (is("--document")) {
      if (!(v = value("--document"))) return 2;
      a->document = QString::fromLocal8Bit(v);
    } else if (is("--screenshot")) {
      if (!(v = value("--screenshot"))) return 2;
      a->screenshot = QString::fromLocal8Bit(v);
    } else if (is("--window-screenshot")) {
      if (!(v = value("--window-screenshot"))) return 2;
      a->window_screenshot = QString::fromLocal8Bit(v);
    } else if (is("--view")) {
      if (!(v = value("--view"))) return 2;
      a->view = QString::fromLocal8Bit(v);
      if (a->view != "front" && a->view != "side" && a->view != "top") return 2;
    } else if (is("--focus")) {
      if (!(v = value("--focus"))) return 2;
      QString error;
      auto ids = skeletonlab::desktop::ParseNodeList(QString::fromLocal8Bit(v), &error);
      if (!ids) {
        std::fprintf(stderr, "skeletonlab-desktop: --focus: %s\n", error.toStdString().c_str());
        return 2;
      }
      a->focus = std::move(*ids);
    } else if (arg == "--frame-selection") {
      a->frame_selection = true;
    } else if (is("--zoom")) {
      if (!(v = value("--zoom"))) return 2;
      char* end = nullptr;
      a->zoom = std::strtod(v, &end);
      if (end == v || *end != '\0' || !(a->zoom > 0) || !std::isfinite(a->zoom)) {
        std::fprintf(stderr, "skeletonlab-desktop: --zoom needs a number above 0\n");
        return 2;
      }
    } else if (arg == "--no-outline") {
      a->no_outline = true;
    } else if (arg == "--balls") {
      a->balls = true;
    } else if (is("--colour-by") || is("--color-by")) {
      if (!(v = value(arg.rfind("--colour-by", 0) == 0 ? "--colour-by" : "--color-by"))) return 2;
      std::string by = v;
      if (by != "kind" && by != "type") return 2;
      a->color_by_type = by == "type";
    } else if (arg == "--review") {
      a->review = true;
    } else if (arg == "--no-mesh") {
      a->no_mesh = true;
    } else if (arg == "--wireframe") {
      a->wireframe = true;
    } else if (arg == "--shortcuts") {
      a->shortcuts = true;
    } else if (is("--measure-fps")) {
      if (!(v = value("--measure-fps"))) return 2;
      a->measure_seconds = std::atof(v);
      if (a->measure_seconds <= 0) return 2;
    } else if (is("--size")) {
      if (!(v = value("--size")) || std::sscanf(v, "%dx%d", &a->width, &a->height) != 2 ||
          a->width < 100 || a->height < 100)
        return 2;
    } else if (is("--samples")) {
      if (!(v = value("--samples"))) return 2;
      a->samples = std::atoi(v);
    } else {
      std::fprintf(stderr, "skeletonlab-desktop: unknown option %s\n", arg.c_str());
      return 2;
    }
  }
  return -1;
}

// The OpenGL renderer's name, from a throwaway context.
QString ProbeRenderer() {
  QOpenGLContext context;
  if (!context.create()) return QString();
  QOffscreenSurface surface;
  surface.setFormat(context.format());
  surface.create();
  if (!context.makeCurrent(&surface)) return QString();
  QString name = QString::fromLatin1(
      reinterpret_cast<const char*>(context.functions()->glGetString(GL_RENDERER)));
  context.doneCurrent();
  return name;
}

// Frames what the options ask for (--focus, --frame-selection) and zooms
// (--zoom). An empty string on success, else what went wrong.
std::string ApplyFraming(const Args& a, skeletonlab::desktop::MainWindow& window) {
  using namespace skeletonlab::desktop;
  Viewport* v = window.viewport();
  if (!a.focus.empty() || a.frame_selection) {
    std::vector<std::uint64_t> ids = a.focus;
    if (a.frame_selection) {
      const SelectionSet& sel = window.model()->selection();
      ids.insert(ids.end(), sel.nodes.begin(), sel.nodes.end());
      for (const LinkPair& b : sel.branches)
        if (auto path = window.model()->mirror().Branch(b))
          ids.insert(ids.end(), path->nodes.begin(), path->nodes.end());
      if (ids.empty()) return "--frame-selection: nothing is selected in the document";
    }
    if (!v->FrameNodes(ids))
      return a.frame_selection ? "--focus / --frame-selection: none of those nodes is in the document"
                               : "--focus: none of those nodes is in the document";
  }
  if (a.zoom != 1) v->ZoomBy(a.zoom);
  return std::string();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace skeletonlab::desktop;
  Args args;
  int parsed = ParseArgs(argc, argv, &args);
  if (parsed == 0) return 0;
  if (parsed == 2) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  // The shortcut table needs no display.
  if (args.shortcuts && qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
    qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  if (args.samples < 0 && !args.shortcuts) {
    QString renderer = ProbeRenderer().toLower();
    bool software = renderer.contains(QLatin1String("llvmpipe")) ||
                    renderer.contains(QLatin1String("softpipe")) ||
                    renderer.contains(QLatin1String("swrast"));
    args.samples = software ? 0 : 4;
  }
  QSurfaceFormat format;
  format.setDepthBufferSize(24);
  format.setSamples(args.samples);
  QSurfaceFormat::setDefaultFormat(format);
  QApplication::setApplicationName(QStringLiteral("skeletonlab-desktop"));
  if (args.shortcuts) {
    std::fputs(ShortcutTableMarkdown().toStdString().c_str(), stdout);
    return 0;
  }
  const bool batch =
      !args.screenshot.isEmpty() || !args.window_screenshot.isEmpty() || args.measure_seconds > 0;
  if (batch && args.document.isEmpty()) {
    std::fputs("skeletonlab-desktop: --screenshot and --measure-fps need --document ID\n", stderr);
    return 2;
  }

  MainWindow window(args.connection);
  window.resize(args.width, args.height);
  Renderer::Options o = window.viewport()->options();
  o.show_balls = args.balls;
  o.show_mesh = !args.no_mesh;
  o.mesh_wireframe = args.wireframe;
  o.mesh_outline = !args.no_outline;
  o.color_by_type = args.color_by_type;
  window.viewport()->SetOptions(o);
  if (QAction* a = window.action(QStringLiteral("view.balls"))) a->setChecked(o.show_balls);
  if (QAction* a = window.action(QStringLiteral("view.mesh"))) a->setChecked(o.show_mesh);
  if (QAction* a = window.action(QStringLiteral("view.wireframe"))) a->setChecked(o.mesh_wireframe);
  if (QAction* a = window.action(QStringLiteral("view.mesh_outline"))) a->setChecked(o.mesh_outline);
  if (QAction* a = window.action(QStringLiteral("view.color_by_type")))
    a->setChecked(o.color_by_type);
  if (args.review) window.viewport()->SetReviewMode(true);
  window.show();
  if (!window.Connect()) {
    if (batch) {
      std::fprintf(stderr, "skeletonlab-desktop: %s\n",
                   window.messages()->last_error().toStdString().c_str());
      return 1;
    }
  } else if (!args.document.isEmpty()) {
    window.OpenDocument(args.document);
  } else if (!batch) {
    QTimer::singleShot(0, &window, [&window] { window.Trigger(QStringLiteral("file.open")); });
  }
  const Camera::Preset preset = args.view == "side"  ? Camera::Preset::kSide
                                : args.view == "top" ? Camera::Preset::kTop
                                                     : Camera::Preset::kFront;
  if (!batch) {
    // The view options apply once, when the document is first shown (the
    // selection read answers a moment later: framing it waits for it).
    const bool framing = !args.focus.empty() || args.frame_selection || args.zoom != 1 ||
                         args.view != QLatin1String("front");
    if (framing) {
      auto applied = std::make_shared<bool>(false);
      auto apply = [&window, &args, preset, applied] {
        if (*applied) return;  // the first document only
        *applied = true;
        // Once the reads in flight (the selection's among them) have
        // answered, or after 5 s.
        auto* wait = new QTimer(&window);
        auto started = std::make_shared<QElapsedTimer>();
        started->start();
        QObject::connect(wait, &QTimer::timeout, &window, [&window, &args, preset, wait, started] {
          if (window.session()->running() > 0 && started->elapsed() < 5000) return;
          wait->stop();
          wait->deleteLater();
          window.viewport()->SetPreset(preset);
          std::string error = ApplyFraming(args, window);
          if (!error.empty()) window.ShowError(QString::fromStdString(error));
        });
        wait->start(50);
      };
      if (window.IsReady())
        apply();
      else
        QObject::connect(&window, &MainWindow::ready, &window, apply);
    }
    return app.exec();
  }

  int exit_code = 1;
  QObject::connect(window.model(), &DocumentModel::failed, &app, [&](const QString& m) {
    std::fprintf(stderr, "skeletonlab-desktop: %s\n", m.toStdString().c_str());
    app.exit(1);
  });
  auto run = [&] {
    Viewport* v = window.viewport();
    if (!v->gl_ready()) {
      std::fprintf(stderr, "skeletonlab-desktop: no usable OpenGL: %s\n",
                   v->gl_error().toStdString().c_str());
      app.exit(1);
      return;
    }
    v->SetPreset(preset);
    // Let the layout settle and the panels' reads (history) answer first.
    auto* settle = new QTimer(&app);
    auto started = std::make_shared<QElapsedTimer>();
    started->start();
    settle->start(50);
    QObject::connect(settle, &QTimer::timeout, &app, [&, settle, started] {
      // (The review marks too: their read follows the snapshot.)
      if (started->elapsed() < 200 ||
          ((window.session()->running() > 0 ||
            (args.review &&
             (window.model()->review()->busy() || !window.model()->review()->marks().known))) &&
           started->elapsed() < 5000))
        return;
      settle->stop();
      Viewport* v = window.viewport();
      // The mesh and the selection are in: fit again, then frame.
      v->SetPreset(preset);
      std::string framing_error = ApplyFraming(args, window);
      if (!framing_error.empty()) {
        std::fprintf(stderr, "skeletonlab-desktop: %s\n", framing_error.c_str());
        app.exit(1);
        return;
      }
      if (args.measure_seconds > 0) {
        v->StartMeasuring();
        QTimer::singleShot(int(args.measure_seconds * 1000), &app, [&] {
          std::uint64_t frames = 0;
          double render_ms = 0;
          double fps = window.viewport()->StopMeasuring(&frames, &render_ms);
          const DocumentMirror& m = window.model()->mirror();
          std::printf(
              "fps %.1f (%llu frames in %.1f s) render_ms %.1f nodes %zu links %zu mesh_faces %zu "
              "size %dx%d "
              "renderer \"%s\"\n",
              fps, static_cast<unsigned long long>(frames), args.measure_seconds, render_ms,
              m.node_count(), m.link_count(),
              window.model()->mesh() ? window.model()->mesh()->face_count() : 0,
              window.viewport()->width(), window.viewport()->height(),
              window.viewport()->gl_renderer_name().toStdString().c_str());
          std::fflush(stdout);
          exit_code = 0;
          app.exit(0);
        });
        return;
      }
      bool ok = true;
      if (!args.screenshot.isEmpty()) ok &= v->Grab().save(args.screenshot, "PNG");
      if (!args.window_screenshot.isEmpty()) {
        // Grabbing the window re-renders the 3D view without its painted
        // overlay (names, comment markers, axes): draw the view's own frame
        // over it.
        QPixmap shot = window.grab();
        {
          QPainter painter(&shot);
          painter.drawImage(QRect(v->mapTo(&window, QPoint(0, 0)), v->size()), v->Grab());
        }
        ok &= shot.save(args.window_screenshot, "PNG");
      }
      if (!ok) std::fputs("skeletonlab-desktop: cannot write the picture\n", stderr);
      exit_code = ok ? 0 : 1;
      app.exit(exit_code);
    });
  };
  if (window.IsReady())
    QTimer::singleShot(0, &app, run);
  else
    QObject::connect(&window, &MainWindow::ready, &app, run);
  QTimer::singleShot(120000, &app, [&] {
    std::fputs("skeletonlab-desktop: the document did not load within 120 s\n", stderr);
    app.exit(1);
  });
  int rc = app.exec();
  return rc != 0 ? rc : exit_code;
}
