// The File menu: the connection, documents on the server, skeleton files in
// and out (formats from the descriptor: v1::Formats), meshes, pictures.
#include <QApplication>
#include <QFileDialog>
#include <QFileInfo>
#include <fstream>

#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

// A file transfer's bytes as the job's progress, under `stage`.
client::TransferCallback TransferProgress(Job* job, QString stage) {
  return [job, stage](std::uint64_t done, std::uint64_t total) {
    job->ReportProgress(total ? double(done) / total : -1, stage);
  };
}

// "Skeletons (*.skel *.cg ...);;All files (*)", from the formats' file endings.
QString SkeletonFilter() {
  QStringList patterns;
  for (v1::SkeletonFormat f : v1::Formats()) {
    const auto* value = v1::SkeletonFormat_descriptor()->FindValueByNumber(f);
    for (const std::string& ext : value->options().GetExtension(v1::format).extensions())
      patterns << QStringLiteral("*") + QString::fromStdString(ext);
  }
  return QStringLiteral("Skeletons (%1);;All files (*)").arg(patterns.join(QLatin1Char(' ')));
}

const char kMeshFilter[] = "Meshes (*.off *.obj *.ply *.stl);;All files (*)";

QString ImportTip() {
  QStringList names;
  for (v1::SkeletonFormat f : v1::Formats()) names << QString::fromStdString(v1::FormatName(f));
  return QStringLiteral("Import a skeleton file (%1) as a new document")
      .arg(names.join(QStringLiteral(", ")));
}

void Connect(ActionContext& c) {
  MainWindow* w = c.window();
  auto* d = new ConnectionDialog(c.session()->options(), w);
  c.Open(d, [w, d] {
    QString error;
    QString document = w->model()->document();
    w->model()->Close();
    if (!w->session()->Reconfigure(d->options(), &error)) {
      w->ShowError(QStringLiteral("Cannot use these connection settings: %1").arg(error));
      return;
    }
    w->messages()->ShowInfo(
        QStringLiteral("Connected to %1").arg(QString::fromStdString(d->options().address)));
    if (!document.isEmpty())
      w->OpenDocument(document);
    else
      w->Trigger(QStringLiteral("file.open"));
    w->UpdateStatus();
  });
}

void Open(ActionContext& c) {
  MainWindow* w = c.window();
  auto* d = new OpenDocumentDialog(c.session(), w);
  c.Open(d, [w, d] {
    if (!d->document().isEmpty()) w->OpenDocument(d->document());
  });
}

void Import(ActionContext& c) {
  MainWindow* w = c.window();
  QString path =
      QFileDialog::getOpenFileName(w, QStringLiteral("Import a skeleton"), QString(), SkeletonFilter());
  if (path.isEmpty()) return;
  std::string file = path.toStdString();
  v1::ImportHeader header;
  header.set_format(v1::FormatFromPath(file));
  c.session()->Long<v1::ImportDocumentResponse>(
      QStringLiteral("Import %1").arg(QFileInfo(path).fileName()),
      [file, header](client::Client& cl, Job* job) {
        client::CallOptions call;
        call.cancel = job->token();
        return cl.ImportFile(file, header, TransferProgress(job, QStringLiteral("uploading")), call);
      },
      w,
      [w](client::Result<v1::ImportDocumentResponse> r) {
        if (!r.ok()) {
          w->ShowError(ReadableError(r.error(), QStringLiteral("Import")), r.error().nodes);
          return;
        }
        QStringList repairs;
        for (const v1::ImportRepair& rep : r->report().repairs())
          repairs
              << QStringLiteral("%1 x%2").arg(QString::fromStdString(rep.kind())).arg(rep.count());
        w->messages()->ShowInfo(QStringLiteral("Imported %1 nodes, %2 links, %3 components%4")
                                    .arg(r->report().nodes())
                                    .arg(r->report().links())
                                    .arg(r->report().components())
                                    .arg(repairs.isEmpty()
                                             ? QString()
                                             : QStringLiteral(" (repaired: %1)")
                                                   .arg(repairs.join(QStringLiteral(", ")))));
        w->OpenDocument(QString::fromStdString(r->document().id()));
      });
}

void Export(ActionContext& c) {
  if (!c.has_document()) return;
  MainWindow* w = c.window();
  QString path = QFileDialog::getSaveFileName(
      w, QStringLiteral("Export the document"),
      QString::fromStdString(c.mirror().name()) + QStringLiteral(".skel"), SkeletonFilter());
  if (path.isEmpty()) return;
  v1::ExportDocumentRequest req;
  req.set_id(c.model()->document().toStdString());
  req.set_format(v1::FormatFromPath(path.toStdString()));
  if (req.format() == v1::SKELETON_FORMAT_UNSPECIFIED) req.set_format(v1::JSON);
  std::string file = path.toStdString();
  c.session()->Long<v1::ExportReport>(
      QStringLiteral("Export"),
      [req, file](client::Client& cl, Job* job) -> client::Result<v1::ExportReport> {
        client::CallOptions call;
        call.cancel = job->token();
        auto r = cl.ExportDocument(req, TransferProgress(job, QStringLiteral("downloading")), call);
        if (!r.ok()) return r.error();
        std::ofstream out(file, std::ios::binary);
        out.write(r->data.data(), std::streamsize(r->data.size()));
        if (!out)
          return client::Error::Make(grpc::StatusCode::INVALID_ARGUMENT, "cannot write " + file);
        return r->report;
      },
      w,
      [w, path](client::Result<v1::ExportReport> r) {
        if (!r.ok()) {
          w->ShowError(ReadableError(r.error(), QStringLiteral("Export")));
          return;
        }
        QStringList lost;
        for (const std::string& l : r->lost()) lost << QString::fromStdString(l);
        w->messages()->ShowInfo(QStringLiteral("Exported revision %1 to %2%3")
                                    .arg(r->revision())
                                    .arg(path)
                                    .arg(lost.isEmpty()
                                             ? QString()
                                             : QStringLiteral(" (the format cannot hold: %1)")
                                                   .arg(lost.join(QStringLiteral(", ")))));
      });
}

void AttachMesh(ActionContext& c) {
  if (!c.has_document()) {
    c.Error(QStringLiteral("Open a document first; the mesh is attached to it."));
    return;
  }
  MainWindow* w = c.window();
  QString path = QFileDialog::getOpenFileName(w, QStringLiteral("Attach a mesh"), QString(),
                                              QString::fromLatin1(kMeshFilter));
  if (path.isEmpty()) return;
  std::string file = path.toStdString();
  std::string document = c.model()->document().toStdString();
  c.session()->Long<v1::Mesh>(
      QStringLiteral("Attach mesh"),
      [file, document](client::Client& cl, Job* job) -> client::Result<v1::Mesh> {
        client::CallOptions call;
        call.cancel = job->token();
        auto up = cl.UploadMeshFile(file, TransferProgress(job, QStringLiteral("uploading")), call);
        if (!up.ok()) return up.error();
        v1::AttachMeshRequest req;
        req.set_document(document);
        req.set_mesh(up->id());
        return cl.AttachMesh(req);
      },
      w,
      [w](client::Result<v1::Mesh> r) {
        if (!r.ok()) {
          w->ShowError(ReadableError(r.error(), QStringLiteral("Attaching the mesh")));
          return;
        }
        w->messages()->ShowInfo(
            QStringLiteral("Attached mesh %1: %2 faces, %3")
                .arg(QString::fromStdString(r->name()))
                .arg(r->faces())
                .arg(r->closed() ? QStringLiteral("closed")
                                 : QStringLiteral("open (inside tests refused)")));
        w->model()->ReloadMesh(r->id());
      });
}

void Extract(ActionContext& c) {
  MainWindow* w = c.window();
  QString path = QFileDialog::getOpenFileName(w, QStringLiteral("Extract a skeleton from a mesh"),
                                              QString(), QString::fromLatin1(kMeshFilter));
  if (path.isEmpty()) return;
  std::string file = path.toStdString();
  std::string name = QFileInfo(path).completeBaseName().toStdString();
  c.session()->Long<v1::ImportDocumentResponse>(
      QStringLiteral("Extract"),
      [file, name](client::Client& cl, Job* job) -> client::Result<v1::ImportDocumentResponse> {
        client::CallOptions call;
        call.cancel = job->token();
        auto up = cl.UploadMeshFile(file, TransferProgress(job, QStringLiteral("uploading")), call);
        if (!up.ok()) return up.error();
        v1::ExtractSkeletonRequest req;
        req.set_mesh(up->id());
        req.set_name(name);
        return cl.ExtractSkeleton(
            req,
            [job](const v1::Progress& p) {
              job->ReportProgress(p.fraction(), QString::fromStdString(p.stage()));
            },
            call);
      },
      w,
      [w](client::Result<v1::ImportDocumentResponse> r) {
        if (!r.ok()) {
          if (r.error().code == grpc::StatusCode::CANCELLED)
            w->messages()->ShowInfo(QStringLiteral("Extraction cancelled; nothing was created"));
          else
            w->ShowError(ReadableError(r.error(), QStringLiteral("Extraction")));
          return;
        }
        w->messages()->ShowInfo(QStringLiteral("Extracted %1 nodes").arg(r->report().nodes()));
        w->OpenDocument(QString::fromStdString(r->document().id()));
      });
}

void Picture(ActionContext& c) {
  QString path =
      QFileDialog::getSaveFileName(c.window(), QStringLiteral("Save picture"),
                                   QStringLiteral("skeleton.png"), QStringLiteral("PNG (*.png)"));
  if (path.isEmpty()) return;
  if (!c.viewport()->Grab().save(path))
    c.Error(QStringLiteral("Cannot write %1").arg(path));
  else
    c.Info(QStringLiteral("Saved %1").arg(path));
}

const ActionRegistration kConnect{{
    .id = "file.connect",
    .label = "Connect to server...",
    .menu = "File",
    .tip = "Choose the server, your user name or token",
    .order = 10,
    .run = Connect,
}};
const ActionRegistration kOpen{{
    .id = "file.open",
    .label = "Open document...",
    .menu = "File",
    .shortcut = "Ctrl+O",
    .tip = "Open a document stored on the server",
    .order = 20,
    .toolbar = true,
    .run = Open,
}};
const ActionRegistration kImport{{
    .id = "file.import",
    .label = "Import skeleton...",
    .menu = "File",
    .shortcut = "Ctrl+I",
    .tip_text = ImportTip,
    .order = 30,
    .toolbar = true,
    .run = Import,
}};
const ActionRegistration kExport{{
    .id = "file.export",
    .label = "Export...",
    .menu = "File",
    .shortcut = "Ctrl+E",
    .tip = "Export the document to a file",
    .order = 40,
    .needs_document = true,
    .run = Export,
}};
const ActionRegistration kAttachMesh{{
    .id = "file.attach_mesh",
    .label = "Attach mesh...",
    .menu = "File",
    .shortcut = "Ctrl+U",
    .tip = "Upload a mesh (OFF, OBJ, PLY, STL) and attach it to the document",
    .order = 50,
    .run = AttachMesh,
}};
const ActionRegistration kExtract{{
    .id = "file.extract",
    .label = "New from mesh (extract)...",
    .menu = "File",
    .shortcut = "Ctrl+N",
    .tip = "Extract a skeleton from a mesh by mean-curvature flow into a new document",
    .order = 60,
    .run = Extract,
}};
const ActionRegistration kPicture{{
    .id = "file.picture",
    .label = "Save picture...",
    .menu = "File",
    .shortcut = "Ctrl+P",
    .tip = "Save the view as a PNG picture",
    .order = 70,
    .run = Picture,
}};
const ActionRegistration kQuit{{
    .id = "file.quit",
    .label = "Quit",
    .menu = "File",
    .shortcut = "Ctrl+Q",
    .tip = "Close the editor",
    .order = 80,
    .run = [](ActionContext& c) { c.window()->close(); },
}};

}  // namespace
}  // namespace skeletonlab::desktop
