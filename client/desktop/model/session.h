// Session: the desktop's connection to a skeletonlab-server and the way every
// call leaves the interface thread.
//
//   Session s(options);              // options: address, token, user, TLS
//   if (!s.Open(&why)) ...;          // INVALID_ARGUMENT for unreadable TLS files
//   s.Edit<v1::ApplyCommandsResponse>(
//       [req](client::Client& c) { return c.ApplyCommands(req); },
//       this, [](client::Result<v1::ApplyCommandsResponse> r) { ... });
//
// Calls run on worker threads; `done` runs later on the interface thread (in
// the event loop of `context`, and not at all once `context` is destroyed).
// Three lanes:
//   Edit  one thread, first in first out: commands, undo and redo, selection
//         changes and comments reach the server in the order the user made
//         them (a drag's moves, then the undo pressed after it);
//   Read  a few threads for reads that may run in any order (history, lists,
//         mesh downloads);
//   Long  a thread per long operation (import, export, mesh upload,
//         extraction, progress-reporting commands), each with a Job that
//         reports progress and can be cancelled (the server commits nothing
//         for a cancelled call).
// The destructor cancels running jobs and waits for every worker.
//
// Thread-safety: create, use and destroy on the interface thread; the
// functions given to the lanes run on workers and must only use the Client
// and their own captures.
#pragma once

#include <QObject>
#include <QPointer>
#include <QString>
#include <QThreadPool>
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>

#include "client/cpp/client.h"
#include "client/cpp/connection.h"

namespace skeletonlab::desktop {

namespace v1 = ::skeletonlab::v1;

// A long operation in progress. Emits progress on the interface thread;
// cancel() may be called any time (a finished job ignores it).
class Job : public QObject {
  Q_OBJECT
 public:
  explicit Job(QString title, QObject* parent = nullptr) : QObject(parent), title_(title) {}
  const QString& title() const { return title_; }
  client::CancelToken* token() { return &token_; }
  bool finished() const { return finished_; }

  // Called from the worker: coalesces into one queued progress signal.
  void ReportProgress(double fraction, const QString& stage);
  void MarkFinished();

 public slots:
  void cancel() { token_.Cancel(); }

 signals:
  // fraction in [0, 1], or < 0 when unknown.
  void progress(double fraction, const QString& stage);
  void done();

 private:
  QString title_;
  client::CancelToken token_;
  std::mutex mu_;
  double fraction_ = -1;
  QString stage_;
  bool queued_ = false;
  bool finished_ = false;
};

class Session : public QObject {
  Q_OBJECT
 public:
  explicit Session(client::ConnectionOptions options, QObject* parent = nullptr);
  ~Session() override;

  // Opens the channel (lazily connecting). False with *error set when the
  // options are unusable.
  bool Open(QString* error);
  // Replaces the options and opens a new channel; calls already running keep
  // the old one until they end.
  bool Reconfigure(client::ConnectionOptions options, QString* error);
  bool is_open() const { return client_ != nullptr; }

  const client::ConnectionOptions& options() const { return options_; }
  const std::shared_ptr<client::Connection>& connection() const { return connection_; }
  // The user the server knows this session as, learned from the first
  // selection read; empty until then.
  const QString& user() const { return user_; }
  void set_user(QString user) { user_ = std::move(user); }

  template <typename R>
  using Done = std::function<void(client::Result<R>)>;

  template <typename R>
  void Edit(std::function<client::Result<R>(client::Client&)> work, QObject* context,
            Done<R> done) {
    Run<R>(&edit_lane_, std::move(work), context, std::move(done));
  }
  template <typename R>
  void Read(std::function<client::Result<R>(client::Client&)> work, QObject* context,
            Done<R> done) {
    Run<R>(&read_lane_, std::move(work), context, std::move(done));
  }
  // `work` receives the job (for its token and progress); the job is
  // returned for a progress panel and is deleted after `done` ran.
  template <typename R>
  Job* Long(const QString& title, std::function<client::Result<R>(client::Client&, Job*)> work,
            QObject* context, Done<R> done) {
    Job* job = new Job(title, this);
    std::shared_ptr<client::Client> c = client_;
    QPointer<QObject> ctx(context);
    QPointer<Job> job_ptr(job);
    ++running_;
    long_lane_.start([this, c, job, ctx, work = std::move(work), done = std::move(done)]() mutable {
      auto result = std::make_shared<client::Result<R>>(work(*c, job));
      job->MarkFinished();
      QMetaObject::invokeMethod(
          this,
          [this, job, ctx, result, done = std::move(done)]() mutable {
            if (ctx) done(std::move(*result));
            emit job->done();
            job->deleteLater();
            --running_;
          },
          Qt::QueuedConnection);
    });
    emit jobStarted(job);
    return job;
  }

  // Calls in flight on every lane.
  int running() const { return running_; }

 signals:
  void jobStarted(Job* job);

 private:
  template <typename R>
  void Run(QThreadPool* lane, std::function<client::Result<R>(client::Client&)> work,
           QObject* context, Done<R> done) {
    std::shared_ptr<client::Client> c = client_;
    QPointer<QObject> ctx(context);
    ++running_;
    lane->start([this, c, ctx, work = std::move(work), done = std::move(done)]() mutable {
      auto result = std::make_shared<client::Result<R>>(work(*c));
      QMetaObject::invokeMethod(
          this,
          [this, ctx, result, done = std::move(done)]() mutable {
            --running_;
            if (ctx) done(std::move(*result));
          },
          Qt::QueuedConnection);
    });
  }

  client::ConnectionOptions options_;
  std::shared_ptr<client::Connection> connection_;
  std::shared_ptr<client::Client> client_;
  QString user_;
  QThreadPool edit_lane_;
  QThreadPool read_lane_;
  QThreadPool long_lane_;
  int running_ = 0;
};

}  // namespace skeletonlab::desktop
