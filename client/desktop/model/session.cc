#include "client/desktop/model/session.h"

namespace skeletonlab::desktop {

void Job::ReportProgress(double fraction, const QString& stage) {
  std::lock_guard lock(mu_);
  fraction_ = fraction;
  stage_ = stage;
  if (queued_) return;
  queued_ = true;
  QMetaObject::invokeMethod(
      this,
      [this] {
        double f;
        QString s;
        {
          std::lock_guard lock(mu_);
          queued_ = false;
          f = fraction_;
          s = stage_;
        }
        emit progress(f, s);
      },
      Qt::QueuedConnection);
}

void Job::MarkFinished() {
  std::lock_guard lock(mu_);
  finished_ = true;
}

Session::Session(client::ConnectionOptions options, QObject* parent)
    : QObject(parent), options_(std::move(options)) {
  edit_lane_.setMaxThreadCount(1);
  read_lane_.setMaxThreadCount(3);
  long_lane_.setMaxThreadCount(4);
  // Workers stay alive between calls: a drag sends a command every frame.
  edit_lane_.setExpiryTimeout(-1);
}

Session::~Session() {
  for (Job* job : findChildren<Job*>()) job->cancel();
  long_lane_.waitForDone();
  edit_lane_.waitForDone();
  read_lane_.waitForDone();
}

bool Session::Open(QString* error) {
  auto c = client::Connection::Open(options_);
  if (!c.ok()) {
    if (error) *error = QString::fromStdString(c.error().ToString());
    return false;
  }
  connection_ = *c;
  client_ = std::make_shared<client::Client>(connection_);
  return true;
}

bool Session::Reconfigure(client::ConnectionOptions options, QString* error) {
  client::ConnectionOptions old = options_;
  options_ = std::move(options);
  if (!Open(error)) {
    options_ = old;
    return false;
  }
  user_.clear();
  return true;
}

}  // namespace skeletonlab::desktop
