// Dialogs: the connection dialog, the document browser, a form for the
// parameters of an operation, the step-by-step removal of a branching node,
// and the quality report. Every dialog is opened window-modal with open()
// (the event loop keeps running: the replica and the network go on) and
// reports through accepted()/finished().
#pragma once

#include <QDialog>
#include <QMap>
#include <QString>
#include <QVector3D>
#include <functional>
#include <optional>
#include <vector>

#include "client/cpp/connection.h"
#include "client/desktop/model/document_mirror.h"
#include "client/desktop/model/session.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QLineEdit;
class QListWidget;
class QSpinBox;
class QStackedWidget;
class QTableWidget;
class QTextBrowser;
class QPushButton;
class QRadioButton;
class QSlider;

namespace google::protobuf {
class EnumDescriptor;
}

namespace skeletonlab::desktop {

// Address, user name or token, TLS files.
class ConnectionDialog : public QDialog {
  Q_OBJECT
 public:
  ConnectionDialog(const client::ConnectionOptions& current, QWidget* parent);
  client::ConnectionOptions options() const;

 private:
  client::ConnectionOptions base_;
  QLineEdit *address_, *user_, *token_, *ca_, *cert_, *key_;
  QCheckBox* tls_;
};

// The documents the caller can see; double-click or Open picks one.
class OpenDocumentDialog : public QDialog {
  Q_OBJECT
 public:
  OpenDocumentDialog(Session* session, QWidget* parent);
  QString document() const { return chosen_; }
  // Reloads the list (asynchronously).
  void Refresh();

 private:
  Session* session_;
  QTableWidget* table_;
  QLabel* status_;
  QString chosen_;
};

// A form of typed fields for an operation's parameters. Optional fields have
// a "default" box: unchecked means "let the server use its default".
class ParameterDialog : public QDialog {
  Q_OBJECT
 public:
  ParameterDialog(const QString& title, const QString& explanation, QWidget* parent);

  void AddDouble(const QString& key, const QString& label, double value, double min, double max,
                 int decimals = 4, const QString& tip = {});
  void AddOptionalDouble(const QString& key, const QString& label, double value, double min,
                         double max, const QString& default_text, int decimals = 4);
  void AddInt(const QString& key, const QString& label, int value, int min, int max);
  void AddOptionalInt(const QString& key, const QString& label, int value, int min, int max,
                      const QString& default_text);
  void AddBool(const QString& key, const QString& label, bool value);
  void AddChoice(const QString& key, const QString& label, const QStringList& choices,
                 int current = 0);
  // A choice among an enum's values (v1::NamedValues, in declaration order),
  // each labelled by `labels` (by number) or by its name ("Ellipse fit");
  // `current` is a value's number. EnumValue() reads the chosen number.
  void AddEnum(const QString& key, const QString& label, const google::protobuf::EnumDescriptor* e,
               const QMap<int, QString>& labels = {}, int current = 0);
  void AddVector(const QString& key, const QString& label, QVector3D value);
  // A line of text, with `suggestions` to pick from (an editable list).
  void AddText(const QString& key, const QString& label, const QString& value,
               const QStringList& suggestions = {}, const QString& placeholder = {});
  void AddNote(const QString& text);
  // A check of the fields run by Apply: a non-empty text is an error, shown
  // in the dialog, which stays open.
  void AddCheck(std::function<QString()> check);

  // Apply: runs the checks, then closes with accepted().
  void accept() override;
  // The error of the last refused Apply (empty if none).
  QString error() const;

  double Double(const QString& key) const;
  std::optional<double> OptionalDouble(const QString& key) const;
  int Int(const QString& key) const;
  std::optional<int> OptionalInt(const QString& key) const;
  bool Bool(const QString& key) const;
  int Choice(const QString& key) const;
  int EnumValue(const QString& key) const;
  QVector3D Vector(const QString& key) const;
  QString Text(const QString& key) const;  // as typed (not trimmed)

  // For tests and scripted use: sets a field by key.
  void SetDouble(const QString& key, double v);
  void SetInt(const QString& key, int v);
  void SetBool(const QString& key, bool v);
  void SetChoice(const QString& key, int index);
  void SetText(const QString& key, const QString& v);
  QComboBox* ChoiceBox(const QString& key) const { return choices_.value(key); }
  QSpinBox* IntBox(const QString& key) const { return ints_.value(key); }
  QComboBox* TextBox(const QString& key) const { return texts_.value(key); }

 private:
  QFormLayout* form_;
  QLabel* error_;
  std::vector<std::function<QString()>> checks_;
  QMap<QString, QDoubleSpinBox*> doubles_;
  QMap<QString, QSpinBox*> ints_;
  QMap<QString, QCheckBox*> bools_;
  QMap<QString, QCheckBox*> defaults_;  // for optional fields: checked = use the default
  QMap<QString, QComboBox*> choices_;
  QMap<QString, QComboBox*> texts_;
  QMap<QString, std::array<QDoubleSpinBox*, 3>> vectors_;
};

// Removing a branching node, step by step (the paper's users found the
// transfer unclear):
//   1. what the node is and the two choices, each explained;
//   2. (transfer) which neighbour receives the links: a list, or a click in
//      the view; the chosen neighbour is highlighted;
//   3. what will happen, as the server computes it (a validate-only call),
//      then Remove.
class RemoveBranchingDialog : public QDialog {
  Q_OBJECT
 public:
  // `preview` asks the server for the delta of a choice (validate only) and
  // calls back with a one-line description or an error text.
  using Preview = std::function<void(std::optional<std::uint64_t> transfer_to,
                                     std::function<void(bool ok, QString text)> done)>;
  RemoveBranchingDialog(std::uint64_t node, const std::vector<std::uint64_t>& neighbours,
                        const DocumentMirror& mirror, Preview preview, QWidget* parent);

  bool transfer() const;
  std::optional<std::uint64_t> transfer_to() const;
  int step() const { return step_; }
  // Selects a neighbour (from the list or from a click in the view).
  void ChooseNeighbour(std::uint64_t id);

  QPushButton* next_button() const { return next_; }
  QRadioButton* transfer_button() const { return transfer_; }

 signals:
  // The user wants to pick the neighbour in the view.
  void pickInView();
  // The highlighted neighbour changed (for the view).
  void neighbourChanged(std::uint64_t id);

 private:
  void Go(int step);
  void UpdatePreview();

  std::uint64_t node_;
  std::vector<std::uint64_t> neighbours_;
  Preview preview_;
  int step_ = 0;
  QStackedWidget* pages_;
  QRadioButton *detach_, *transfer_;
  QListWidget* list_;
  QLabel* summary_;
  QPushButton *back_, *next_;
};

// Slides a joint with a live slider: every slider move is a command with one
// merge key (the whole slide is one undo step).
class SlideDialog : public QDialog {
  Q_OBJECT
 public:
  SlideDialog(std::uint64_t node, std::uint64_t low_neighbour, std::uint64_t high_neighbour,
              double t, QWidget* parent);
  double t() const;
  void SetT(double t);

 signals:
  void slid(double t);

 private:
  QSlider* slider_;
  QLabel* value_;
};

// The quality report of check (docs/architecture.md, "Check and extract").
// With a closed mesh it counts the nodes outside; with an open one it says
// that inside and outside are not defined there, and shows what the server
// still measured: the distances to the surface and the centeredness where
// sections close. "no mesh" only without a mesh.
class CheckDialog : public QDialog {
  Q_OBJECT
 public:
  CheckDialog(const v1::CheckReport& report, QWidget* parent);
  // The report as shown, in plain text.
  QString text() const;

 signals:
  void selectNodes(const std::vector<std::uint64_t>& nodes);
  void selectBranches(const std::vector<LinkPair>& branches);

 private:
  QTextBrowser* text_ = nullptr;
};

// The document's members (Document > Members...): its owner and everyone it
// is shared with, with their roles, as the server says (GetDocument). The
// owner adds a user as editor or viewer, changes a member's role or removes
// them (DocumentService.ShareDocument; the list follows the answer). Anyone
// else sees the owner and their own role, read-only, and is told that only
// the owner can share. Refusals are shown in the dialog, readable
// (ReadableError), and sent to error().
class MembersDialog : public QDialog {
  Q_OBJECT
 public:
  MembersDialog(Session* session, const QString& document, QWidget* parent);
  // Reads the members again (asynchronously).
  void Reload();
  // Owner only: shares with `user` as `role` ("editor" or "viewer"), or
  // removes them (empty role).
  void Share(const QString& user, const QString& role);

  bool is_owner() const { return owner_; }
  bool loaded() const { return loaded_; }
  // Answers of ShareDocument so far (for tests).
  int shares_answered() const { return shares_answered_; }
  QTableWidget* table() const { return table_; }
  QLineEdit* user_edit() const { return user_; }
  QComboBox* role_box() const { return role_; }
  QPushButton* add_button() const { return add_; }
  QLabel* note() const { return note_; }
  QLabel* status() const { return status_; }

 signals:
  void error(const QString& message);

 private:
  void Show(const std::string& owner, const std::string& role,
            const std::vector<std::pair<std::string, std::string>>& shares);

  Session* session_;
  QString document_;
  bool owner_ = false, loaded_ = false;
  int shares_answered_ = 0;
  std::string owner_name_;
  QTableWidget* table_;
  QLabel *note_, *status_;
  QWidget* add_row_;
  QLineEdit* user_;
  QComboBox* role_;
  QPushButton* add_;
};

// The shortcut table (Help > Shortcuts).
class ShortcutsDialog : public QDialog {
  Q_OBJECT
 public:
  explicit ShortcutsDialog(QWidget* parent);
};

// The shortcut and gesture table as Markdown (for the README).
QString ShortcutTableMarkdown();

}  // namespace skeletonlab::desktop
