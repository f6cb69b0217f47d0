#include "client/desktop/view/dialogs.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDateTime>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeySequence>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QRadioButton>
#include <QSlider>
#include <QSpinBox>
#include <QStackedWidget>
#include <QTableWidget>
#include <QTextBrowser>
#include <QVBoxLayout>

#include "client/desktop/model/error_text.h"
#include "client/desktop/tools/operations.h"
#include "skeletonlab/v1/catalog.h"

namespace skeletonlab::desktop {

// ---------------------------------------------------------------- connection

ConnectionDialog::ConnectionDialog(const client::ConnectionOptions& current, QWidget* parent)
    : QDialog(parent), base_(current) {
  setWindowTitle(QStringLiteral("Connect to a SkeletonLab server"));
  setObjectName(QStringLiteral("dialog.connect"));
  auto* form = new QFormLayout;
  address_ = new QLineEdit(QString::fromStdString(current.address));
  address_->setPlaceholderText(QStringLiteral("host:port or unix:PATH"));
  user_ = new QLineEdit(QString::fromStdString(current.user));
  user_->setPlaceholderText(QStringLiteral("a name, on a server without authentication"));
  token_ = new QLineEdit(QString::fromStdString(current.token));
  token_->setEchoMode(QLineEdit::Password);
  token_->setPlaceholderText(QStringLiteral("sent as authorization: Bearer TOKEN"));
  tls_ = new QCheckBox(QStringLiteral("Use TLS"));
  tls_->setChecked(current.tls.enabled);
  ca_ = new QLineEdit(QString::fromStdString(current.tls.ca_file));
  ca_->setPlaceholderText(QStringLiteral("CA file (PEM); empty: the system's"));
  cert_ = new QLineEdit(QString::fromStdString(current.tls.cert_file));
  cert_->setPlaceholderText(QStringLiteral("client certificate (PEM), optional"));
  key_ = new QLineEdit(QString::fromStdString(current.tls.key_file));
  key_->setPlaceholderText(QStringLiteral("client key (PEM), optional"));
  form->addRow(QStringLiteral("Server"), address_);
  form->addRow(QStringLiteral("User"), user_);
  form->addRow(QStringLiteral("Token"), token_);
  form->addRow(QString(), tls_);
  form->addRow(QStringLiteral("CA file"), ca_);
  form->addRow(QStringLiteral("Certificate"), cert_);
  form->addRow(QStringLiteral("Key"), key_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  buttons->button(QDialogButtonBox::Ok)->setText(QStringLiteral("Connect"));
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(buttons);
}

client::ConnectionOptions ConnectionDialog::options() const {
  client::ConnectionOptions o = base_;
  o.address = address_->text().trimmed().toStdString();
  o.user = user_->text().trimmed().toStdString();
  o.token = token_->text().trimmed().toStdString();
  o.tls.enabled = tls_->isChecked();
  o.tls.ca_file = ca_->text().trimmed().toStdString();
  o.tls.cert_file = cert_->text().trimmed().toStdString();
  o.tls.key_file = key_->text().trimmed().toStdString();
  return o;
}

// ---------------------------------------------------------------- open

OpenDocumentDialog::OpenDocumentDialog(Session* session, QWidget* parent)
    : QDialog(parent), session_(session) {
  setWindowTitle(QStringLiteral("Open a document"));
  setObjectName(QStringLiteral("dialog.open"));
  resize(640, 380);
  table_ = new QTableWidget(0, 6);
  table_->setHorizontalHeaderLabels({QStringLiteral("Id"), QStringLiteral("Name"),
                                     QStringLiteral("Revision"), QStringLiteral("Nodes"),
                                     QStringLiteral("Mesh"), QStringLiteral("Owner")});
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  status_ = new QLabel(QStringLiteral("Loading..."));
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Open | QDialogButtonBox::Cancel);
  auto* refresh = buttons->addButton(QStringLiteral("Refresh"), QDialogButtonBox::ResetRole);
  connect(refresh, &QPushButton::clicked, this, &OpenDocumentDialog::Refresh);
  auto accept_row = [this] {
    int row = table_->currentRow();
    if (row < 0) return;
    chosen_ = table_->item(row, 0)->text();
    accept();
  };
  connect(buttons, &QDialogButtonBox::accepted, this, accept_row);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(table_, &QTableWidget::cellDoubleClicked, this, accept_row);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(table_);
  layout->addWidget(status_);
  layout->addWidget(buttons);
  Refresh();
}

void OpenDocumentDialog::Refresh() {
  status_->setText(QStringLiteral("Loading..."));
  session_->Read<std::vector<v1::Document>>(
      [](client::Client& c) { return c.ListAllDocuments(); }, this,
      [this](client::Result<std::vector<v1::Document>> r) {
        if (!r.ok()) {
          status_->setText(ReadableError(r.error(), QStringLiteral("Listing documents")));
          return;
        }
        table_->setRowCount(int(r->size()));
        int row = 0;
        for (const v1::Document& d : *r) {
          QStringList cells = {QString::fromStdString(d.id()),
                               QString::fromStdString(d.name()),
                               QString::number(d.revision()),
                               QString::number(d.nodes()),
                               d.mesh().empty() ? QStringLiteral("-") : QStringLiteral("yes"),
                               QString::fromStdString(d.owner())};
          for (int c = 0; c < cells.size(); ++c)
            table_->setItem(row, c, new QTableWidgetItem(cells[c]));
          ++row;
        }
        table_->resizeColumnsToContents();
        if (row > 0) table_->selectRow(0);
        status_->setText(Counted(qulonglong(row), "document", "documents"));
      });
}

// ---------------------------------------------------------------- members

MembersDialog::MembersDialog(Session* session, const QString& document, QWidget* parent)
    : QDialog(parent), session_(session), document_(document) {
  setWindowTitle(QStringLiteral("Members of %1").arg(document));
  setObjectName(QStringLiteral("dialog.members"));
  resize(480, 360);
  note_ = new QLabel(QStringLiteral("Loading..."));
  note_->setWordWrap(true);
  table_ = new QTableWidget(0, 3);
  table_->setObjectName(QStringLiteral("members"));
  table_->setHorizontalHeaderLabels({QStringLiteral("User"), QStringLiteral("Role"), QString()});
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setSelectionMode(QAbstractItemView::NoSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  // Add a member: a user name and a role.
  add_row_ = new QWidget;
  auto* row = new QHBoxLayout(add_row_);
  row->setContentsMargins(0, 0, 0, 0);
  user_ = new QLineEdit;
  user_->setObjectName(QStringLiteral("members.user"));
  user_->setPlaceholderText(QStringLiteral("user name"));
  role_ = new QComboBox;
  role_->setObjectName(QStringLiteral("members.role"));
  role_->addItems({QStringLiteral("viewer"), QStringLiteral("editor")});
  role_->setToolTip(QStringLiteral(
      "A viewer reads, exports, selects, comments and reviews; an editor may also edit"));
  add_ = new QPushButton(QStringLiteral("Add"));
  add_->setObjectName(QStringLiteral("members.add"));
  row->addWidget(new QLabel(QStringLiteral("Share with")));
  row->addWidget(user_, 1);
  row->addWidget(new QLabel(QStringLiteral("as")));
  row->addWidget(role_);
  row->addWidget(add_);
  auto add = [this] {
    const QString user = user_->text().trimmed();
    if (user.isEmpty()) {
      status_->setText(QStringLiteral("Type the name of the user to share with."));
      return;
    }
    Share(user, role_->currentText());
  };
  connect(add_, &QPushButton::clicked, this, add);
  connect(user_, &QLineEdit::returnPressed, this, add);
  add_row_->setEnabled(false);
  status_ = new QLabel;
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
  auto* refresh = buttons->addButton(QStringLiteral("Refresh"), QDialogButtonBox::ResetRole);
  connect(refresh, &QPushButton::clicked, this, &MembersDialog::Reload);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(note_);
  layout->addWidget(table_, 1);
  layout->addWidget(add_row_);
  layout->addWidget(status_);
  layout->addWidget(buttons);
  Reload();
}

void MembersDialog::Reload() {
  v1::GetDocumentRequest req;
  req.set_id(document_.toStdString());
  req.set_view(v1::BASIC);
  session_->Read<v1::GetDocumentResponse>(
      [req](client::Client& c) { return c.GetDocument(req); }, this,
      [this](client::Result<v1::GetDocumentResponse> r) {
        if (!r.ok()) {
          const QString text = ReadableError(r.error(), QStringLiteral("Reading the members"));
          status_->setText(text);
          emit error(text);
          return;
        }
        const v1::Document& d = r->document();
        std::vector<std::pair<std::string, std::string>> shares;
        for (const v1::DocumentShare& s : d.shares()) shares.emplace_back(s.user(), s.role());
        Show(d.owner(), d.role(), shares);
      });
}

void MembersDialog::Show(const std::string& owner, const std::string& role,
                         const std::vector<std::pair<std::string, std::string>>& shares) {
  loaded_ = true;
  owner_name_ = owner;
  owner_ = role == "owner";
  const QString me = session_->user();
  const QString owner_text = QString::fromStdString(owner);
  if (owner_) {
    note_->setText(QStringLiteral(
        "You own this document. Editors may do everything you may except sharing and deleting "
        "it; viewers read, export, select, comment and review."));
  } else if (!role.empty()) {
    note_->setText(QStringLiteral("Only the owner, %1, can change who may see this document; you "
                                  "are %2 %3 of it (read-only).")
                       .arg(owner_text,
                            role == "editor" ? QStringLiteral("an") : QStringLiteral("a"),
                            QString::fromStdString(role)));
  } else {
    note_->setText(
        QStringLiteral("Only the owner, %1, can change who may see this document (read-only). "
                       "You have no role of your own on it: this server runs without "
                       "authentication, where roles restrict nothing.")
            .arg(owner_text));
  }
  add_row_->setVisible(owner_);
  add_row_->setEnabled(owner_);
  table_->setRowCount(0);
  auto add_row = [&](const QString& user, const QString& role_text) {
    const int row = table_->rowCount();
    table_->insertRow(row);
    table_->setItem(row, 0, new QTableWidgetItem(user));
    table_->setItem(row, 1, new QTableWidgetItem(role_text));
    return row;
  };
  add_row(owner_text + (me == owner_text ? QStringLiteral(" (you)") : QString()),
          QStringLiteral("owner"));
  for (const auto& [user, r] : shares) {
    const QString name = QString::fromStdString(user);
    const int row = add_row(name, QString::fromStdString(r));
    if (!owner_) continue;
    // The owner changes a role in place, or removes the member.
    auto* box = new QComboBox;
    box->setObjectName(QStringLiteral("members.role.%1").arg(name));
    box->addItems({QStringLiteral("viewer"), QStringLiteral("editor")});
    box->setCurrentText(QString::fromStdString(r));
    connect(box, &QComboBox::currentTextChanged, this,
            [this, name](const QString& role) { Share(name, role); });
    table_->setCellWidget(row, 1, box);
    auto* remove = new QPushButton(QStringLiteral("Remove"));
    remove->setObjectName(QStringLiteral("members.remove.%1").arg(name));
    remove->setToolTip(QStringLiteral("Revoke %1's access (their open views close)").arg(name));
    connect(remove, &QPushButton::clicked, this, [this, name] { Share(name, QString()); });
    table_->setCellWidget(row, 2, remove);
  }
  if (!owner_ && !role.empty() && me != owner_text && shares.empty())
    add_row(me + QStringLiteral(" (you)"), QString::fromStdString(role));
  table_->resizeColumnsToContents();
}

void MembersDialog::Share(const QString& user, const QString& role) {
  if (!owner_) {
    status_->setText(QStringLiteral("Only the owner, %1, can share this document.")
                         .arg(QString::fromStdString(owner_name_)));
    return;
  }
  v1::ShareDocumentRequest req;
  req.set_id(document_.toStdString());
  req.set_user(user.toStdString());
  req.set_role(role.toStdString());
  const QString label = role.isEmpty() ? QStringLiteral("Removing %1").arg(user)
                                       : QStringLiteral("Sharing with %1 as %2").arg(user, role);
  status_->setText(label + QStringLiteral("..."));
  session_->Edit<v1::ShareDocumentResponse>(
      [req](client::Client& c) { return c.ShareDocument(req); }, this,
      [this, label, user, role](client::Result<v1::ShareDocumentResponse> r) {
        ++shares_answered_;
        if (!r.ok()) {
          const QString text = ReadableError(r.error(), label);
          status_->setText(text);
          emit error(text);
          // The list as the server has it (a role box the refusal left wrong).
          Reload();
          return;
        }
        std::vector<std::pair<std::string, std::string>> shares;
        for (const v1::DocumentShare& s : r->shares()) shares.emplace_back(s.user(), s.role());
        Show(owner_name_, "owner", shares);
        status_->setText(role.isEmpty()
                             ? QStringLiteral("%1 no longer has access.").arg(user)
                             : QStringLiteral("%1 is now %2 %3.")
                                   .arg(user,
                                        role == QLatin1String("editor") ? QStringLiteral("an")
                                                                        : QStringLiteral("a"),
                                        role));
        if (!role.isEmpty()) user_->clear();
      });
}

// ---------------------------------------------------------------- parameters

ParameterDialog::ParameterDialog(const QString& title, const QString& explanation, QWidget* parent)
    : QDialog(parent) {
  setWindowTitle(title);
  auto* layout = new QVBoxLayout(this);
  if (!explanation.isEmpty()) {
    auto* label = new QLabel(explanation);
    label->setWordWrap(true);
    label->setMaximumWidth(460);
    layout->addWidget(label);
  }
  form_ = new QFormLayout;
  layout->addLayout(form_);
  error_ = new QLabel;
  error_->setWordWrap(true);
  error_->setMaximumWidth(460);
  error_->setStyleSheet(QStringLiteral("color: #b00020;"));
  error_->hide();
  layout->addWidget(error_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  buttons->button(QDialogButtonBox::Ok)->setText(QStringLiteral("Apply"));
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addWidget(buttons);
}

namespace {
QDoubleSpinBox* MakeDouble(double value, double min, double max, int decimals) {
  auto* s = new QDoubleSpinBox;
  s->setRange(min, max);
  s->setDecimals(decimals);
  s->setValue(value);
  s->setSingleStep(std::max(std::abs(value) * 0.1, std::pow(10.0, -decimals)));
  s->setMinimumWidth(110);
  return s;
}
}  // namespace

void ParameterDialog::AddDouble(const QString& key, const QString& label, double value, double min,
                                double max, int decimals, const QString& tip) {
  auto* s = MakeDouble(value, min, max, decimals);
  s->setToolTip(tip);
  doubles_[key] = s;
  form_->addRow(label, s);
}

void ParameterDialog::AddOptionalDouble(const QString& key, const QString& label, double value,
                                        double min, double max, const QString& default_text,
                                        int decimals) {
  auto* s = MakeDouble(value, min, max, decimals);
  auto* d = new QCheckBox(default_text);
  d->setChecked(true);
  s->setEnabled(false);
  connect(d, &QCheckBox::toggled, s, [s](bool on) { s->setEnabled(!on); });
  auto* row = new QHBoxLayout;
  row->addWidget(s);
  row->addWidget(d);
  doubles_[key] = s;
  defaults_[key] = d;
  form_->addRow(label, row);
}

void ParameterDialog::AddInt(const QString& key, const QString& label, int value, int min,
                             int max) {
  auto* s = new QSpinBox;
  s->setRange(min, max);
  s->setValue(value);
  ints_[key] = s;
  form_->addRow(label, s);
}

void ParameterDialog::AddOptionalInt(const QString& key, const QString& label, int value, int min,
                                     int max, const QString& default_text) {
  auto* s = new QSpinBox;
  s->setRange(min, max);
  s->setValue(value);
  auto* d = new QCheckBox(default_text);
  d->setChecked(true);
  s->setEnabled(false);
  connect(d, &QCheckBox::toggled, s, [s](bool on) { s->setEnabled(!on); });
  auto* row = new QHBoxLayout;
  row->addWidget(s);
  row->addWidget(d);
  ints_[key] = s;
  defaults_[key] = d;
  form_->addRow(label, row);
}

void ParameterDialog::AddBool(const QString& key, const QString& label, bool value) {
  auto* c = new QCheckBox(label);
  c->setChecked(value);
  bools_[key] = c;
  form_->addRow(QString(), c);
}

void ParameterDialog::AddChoice(const QString& key, const QString& label,
                                const QStringList& choices, int current) {
  auto* c = new QComboBox;
  c->addItems(choices);
  c->setCurrentIndex(current);
  choices_[key] = c;
  form_->addRow(label, c);
}

void ParameterDialog::AddEnum(const QString& key, const QString& label,
                              const google::protobuf::EnumDescriptor* e,
                              const QMap<int, QString>& labels, int current) {
  auto* c = new QComboBox;
  for (const google::protobuf::EnumValueDescriptor* v : v1::NamedValues(e)) {
    QString text = labels.value(v->number());
    if (text.isEmpty()) {
      text = QString::fromStdString(v1::ValueName(v, ' '));
      if (!text.isEmpty()) text[0] = text[0].toUpper();
    }
    c->addItem(text, v->number());
    if (v->number() == current) c->setCurrentIndex(c->count() - 1);
  }
  choices_[key] = c;
  form_->addRow(label, c);
}

void ParameterDialog::AddVector(const QString& key, const QString& label, QVector3D value) {
  auto* row = new QHBoxLayout;
  std::array<QDoubleSpinBox*, 3> boxes{};
  for (int k = 0; k < 3; ++k) {
    boxes[k] = MakeDouble(value[k], -1e9, 1e9, 5);
    boxes[k]->setMinimumWidth(90);
    row->addWidget(boxes[k]);
  }
  vectors_[key] = boxes;
  form_->addRow(label, row);
}

void ParameterDialog::AddText(const QString& key, const QString& label, const QString& value,
                              const QStringList& suggestions, const QString& placeholder) {
  auto* c = new QComboBox;
  c->setEditable(true);
  c->setInsertPolicy(QComboBox::NoInsert);
  c->addItems(suggestions);
  c->setCurrentText(value);
  c->setMinimumWidth(200);
  if (!placeholder.isEmpty()) c->lineEdit()->setPlaceholderText(placeholder);
  texts_[key] = c;
  form_->addRow(label, c);
}

void ParameterDialog::AddNote(const QString& text) {
  auto* l = new QLabel(text);
  l->setWordWrap(true);
  l->setStyleSheet(QStringLiteral("color: #555;"));
  form_->addRow(l);
}

void ParameterDialog::AddCheck(std::function<QString()> check) {
  checks_.push_back(std::move(check));
}

void ParameterDialog::accept() {
  for (const auto& check : checks_) {
    QString text = check();
    if (text.isEmpty()) continue;
    error_->setText(text);
    error_->show();
    return;
  }
  error_->clear();
  error_->hide();
  QDialog::accept();
}

QString ParameterDialog::error() const { return error_->text(); }

double ParameterDialog::Double(const QString& key) const { return doubles_.value(key)->value(); }

std::optional<double> ParameterDialog::OptionalDouble(const QString& key) const {
  if (defaults_.contains(key) && defaults_.value(key)->isChecked()) return std::nullopt;
  return doubles_.value(key)->value();
}

int ParameterDialog::Int(const QString& key) const { return ints_.value(key)->value(); }

std::optional<int> ParameterDialog::OptionalInt(const QString& key) const {
  if (defaults_.contains(key) && defaults_.value(key)->isChecked()) return std::nullopt;
  return ints_.value(key)->value();
}

bool ParameterDialog::Bool(const QString& key) const { return bools_.value(key)->isChecked(); }
int ParameterDialog::Choice(const QString& key) const {
  return choices_.value(key)->currentIndex();
}
int ParameterDialog::EnumValue(const QString& key) const {
  return choices_.value(key)->currentData().toInt();
}

QString ParameterDialog::Text(const QString& key) const { return texts_.value(key)->currentText(); }

QVector3D ParameterDialog::Vector(const QString& key) const {
  const auto& b = vectors_[key];
  return QVector3D(b[0]->value(), b[1]->value(), b[2]->value());
}

void ParameterDialog::SetDouble(const QString& key, double v) {
  if (defaults_.contains(key)) defaults_.value(key)->setChecked(false);
  doubles_.value(key)->setValue(v);
}
void ParameterDialog::SetInt(const QString& key, int v) {
  if (defaults_.contains(key)) defaults_.value(key)->setChecked(false);
  ints_.value(key)->setValue(v);
}
void ParameterDialog::SetBool(const QString& key, bool v) { bools_.value(key)->setChecked(v); }
void ParameterDialog::SetChoice(const QString& key, int index) {
  choices_.value(key)->setCurrentIndex(index);
}
void ParameterDialog::SetText(const QString& key, const QString& v) {
  texts_.value(key)->setCurrentText(v);
}

// ---------------------------------------------------------------- remove branching

RemoveBranchingDialog::RemoveBranchingDialog(std::uint64_t node,
                                             const std::vector<std::uint64_t>& neighbours,
                                             const DocumentMirror& mirror, Preview preview,
                                             QWidget* parent)
    : QDialog(parent), node_(node), neighbours_(neighbours), preview_(std::move(preview)) {
  setWindowTitle(QStringLiteral("Remove branching node %1").arg(node));
  setObjectName(QStringLiteral("dialog.remove-branching"));
  pages_ = new QStackedWidget;

  // Step 1: the choice.
  auto* p1 = new QWidget;
  auto* l1 = new QVBoxLayout(p1);
  auto* intro = new QLabel(
      QStringLiteral("<b>Step 1 of 3.</b> Node %1 is a branching node with %2 links. When it is "
                     "removed, its links need somewhere to go. Choose:")
          .arg(node)
          .arg(neighbours.size()));
  intro->setWordWrap(true);
  l1->addWidget(intro);
  detach_ = new QRadioButton(QStringLiteral("Detach: delete its links"));
  auto* detach_text = new QLabel(
      QStringLiteral("Every leaf-ending branch hanging from node %1 is removed whole; the other "
                     "branches lose this end and become leaf-ending. Refused if the rest would "
                     "fall apart into separate pieces.")
          .arg(node));
  detach_text->setWordWrap(true);
  detach_text->setIndent(24);
  transfer_ = new QRadioButton(QStringLiteral("Transfer: give its links to one neighbour"));
  auto* transfer_text =
      new QLabel(QStringLiteral("Every link of node %1 moves to the neighbour you pick next; "
                                "nothing else is removed and the skeleton stays connected.")
                     .arg(node));
  transfer_text->setWordWrap(true);
  transfer_text->setIndent(24);
  transfer_->setChecked(true);
  l1->addWidget(transfer_);
  l1->addWidget(transfer_text);
  l1->addWidget(detach_);
  l1->addWidget(detach_text);
  l1->addStretch();
  pages_->addWidget(p1);

  // Step 2: the neighbour.
  auto* p2 = new QWidget;
  auto* l2 = new QVBoxLayout(p2);
  auto* pick_text = new QLabel(
      QStringLiteral("<b>Step 2 of 3.</b> Which neighbour receives the links of node %1? Pick "
                     "one in the list, or click it in the view (it is highlighted).")
          .arg(node));
  pick_text->setWordWrap(true);
  l2->addWidget(pick_text);
  list_ = new QListWidget;
  for (std::uint64_t n : neighbours) {
    QString kind = QString::fromLatin1(KindName(mirror.Kind(n)));
    auto* item = new QListWidgetItem(
        QStringLiteral("node %1 (%2, %3 links)").arg(n).arg(kind).arg(mirror.Neighbors(n).size()));
    item->setData(Qt::UserRole, QVariant::fromValue<qulonglong>(n));
    list_->addItem(item);
  }
  l2->addWidget(list_);
  auto* pick = new QPushButton(QStringLiteral("Pick in the view"));
  connect(pick, &QPushButton::clicked, this, &RemoveBranchingDialog::pickInView);
  l2->addWidget(pick);
  connect(list_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (row >= 0 && row < int(neighbours_.size())) emit neighbourChanged(neighbours_[row]);
  });
  pages_->addWidget(p2);

  // Step 3: what will happen.
  auto* p3 = new QWidget;
  auto* l3 = new QVBoxLayout(p3);
  auto* confirm =
      new QLabel(QStringLiteral("<b>Step 3 of 3.</b> This is what the server will do:"));
  l3->addWidget(confirm);
  summary_ = new QLabel;
  summary_->setWordWrap(true);
  summary_->setMinimumHeight(60);
  l3->addWidget(summary_);
  l3->addStretch();
  pages_->addWidget(p3);

  back_ = new QPushButton(QStringLiteral("Back"));
  next_ = new QPushButton(QStringLiteral("Next"));
  next_->setDefault(true);
  auto* cancel = new QPushButton(QStringLiteral("Cancel"));
  connect(back_, &QPushButton::clicked, this,
          [this] { Go(step_ == 2 && !transfer() ? 0 : step_ - 1); });
  connect(next_, &QPushButton::clicked, this, [this] {
    if (step_ == 2) {
      accept();
      return;
    }
    if (step_ == 1 && list_->currentRow() < 0) return;
    Go(step_ == 0 && !transfer() ? 2 : step_ + 1);
  });
  connect(cancel, &QPushButton::clicked, this, &QDialog::reject);
  auto* buttons = new QHBoxLayout;
  buttons->addStretch();
  buttons->addWidget(back_);
  buttons->addWidget(next_);
  buttons->addWidget(cancel);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(pages_);
  layout->addLayout(buttons);
  resize(480, 300);
  Go(0);
}

bool RemoveBranchingDialog::transfer() const { return transfer_->isChecked(); }

std::optional<std::uint64_t> RemoveBranchingDialog::transfer_to() const {
  if (!transfer()) return std::nullopt;
  int row = list_->currentRow();
  if (row < 0 || row >= int(neighbours_.size())) return std::nullopt;
  return neighbours_[row];
}

void RemoveBranchingDialog::ChooseNeighbour(std::uint64_t id) {
  for (std::size_t i = 0; i < neighbours_.size(); ++i)
    if (neighbours_[i] == id) list_->setCurrentRow(int(i));
}

void RemoveBranchingDialog::Go(int step) {
  step_ = std::clamp(step, 0, 2);
  pages_->setCurrentIndex(step_);
  back_->setEnabled(step_ > 0);
  next_->setText(step_ == 2 ? QStringLiteral("Remove") : QStringLiteral("Next"));
  if (step_ == 1 && list_->currentRow() < 0 && !neighbours_.empty()) list_->setCurrentRow(0);
  if (step_ == 2) UpdatePreview();
}

void RemoveBranchingDialog::UpdatePreview() {
  summary_->setText(QStringLiteral("Asking the server..."));
  next_->setEnabled(false);
  std::optional<std::uint64_t> to = transfer_to();
  QPointer<RemoveBranchingDialog> self(this);
  preview_(to, [self, to](bool ok, QString text) {
    if (!self) return;
    QString head = to ? QStringLiteral("Node %1 is removed and its links move to node %2.")
                            .arg(self->node_)
                            .arg(*to)
                      : QStringLiteral("Node %1 is removed with its links.").arg(self->node_);
    self->summary_->setText(ok ? head + QStringLiteral(" ") + text : text);
    self->next_->setEnabled(ok);
  });
}

// ---------------------------------------------------------------- slide

SlideDialog::SlideDialog(std::uint64_t node, std::uint64_t low, std::uint64_t high, double t,
                         QWidget* parent)
    : QDialog(parent) {
  setWindowTitle(QStringLiteral("Slide node %1").arg(node));
  setObjectName(QStringLiteral("dialog.slide"));
  auto* layout = new QVBoxLayout(this);
  auto* text = new QLabel(QStringLiteral("Drag to move joint %1 along the segment between node "
                                         "%2 (t = 0) and node %3 (t = 1). The whole slide is "
                                         "one undo step.")
                              .arg(node)
                              .arg(low)
                              .arg(high));
  text->setWordWrap(true);
  layout->addWidget(text);
  auto* row = new QHBoxLayout;
  row->addWidget(new QLabel(QString::number(low)));
  slider_ = new QSlider(Qt::Horizontal);
  slider_->setRange(0, 1000);
  slider_->setValue(int(std::round(std::clamp(t, 0.0, 1.0) * 1000)));
  row->addWidget(slider_, 1);
  row->addWidget(new QLabel(QString::number(high)));
  layout->addLayout(row);
  value_ = new QLabel;
  layout->addWidget(value_);
  auto show = [this] { value_->setText(QStringLiteral("t = %1").arg(this->t(), 0, 'f', 3)); };
  show();
  connect(slider_, &QSlider::valueChanged, this, [this, show] {
    show();
    emit slid(this->t());
  });
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::accept);
  layout->addWidget(buttons);
}

double SlideDialog::t() const { return slider_->value() / 1000.0; }
void SlideDialog::SetT(double t) { slider_->setValue(int(std::round(t * 1000))); }

// ---------------------------------------------------------------- check

CheckDialog::CheckDialog(const v1::CheckReport& r, QWidget* parent) : QDialog(parent) {
  setWindowTitle(QStringLiteral("Quality report (revision %1)").arg(r.revision()));
  setObjectName(QStringLiteral("dialog.check"));
  auto* layout = new QVBoxLayout(this);
  auto* text = text_ = new QTextBrowser;
  QString html = QStringLiteral("<table cellspacing=4>");
  auto row = [&](const QString& k, const QString& v) {
    html += QStringLiteral("<tr><td>%1</td><td align=right><b>%2</b></td></tr>").arg(k, v);
  };
  auto num = [](std::uint64_t v) { return QString::number(v); };
  row(QStringLiteral("Nodes"), num(r.nodes()));
  row(QStringLiteral("Links"), num(r.links()));
  row(QStringLiteral("Leaves / joints / branching / articulations / isolated"),
      QStringLiteral("%1 / %2 / %3 / %4 / %5")
          .arg(r.kinds().leaf())
          .arg(r.kinds().joint())
          .arg(r.kinds().branching())
          .arg(r.kinds().articulation())
          .arg(r.kinds().isolated()));
  row(QStringLiteral("Branches: leaf-ending / internal / looping / ring"),
      QStringLiteral("%1 / %2 / %3 / %4")
          .arg(r.leaf_ending_branches())
          .arg(r.internal_branches())
          .arg(r.looping_branches())
          .arg(r.ring_branches()));
  row(QStringLiteral("Components"), num(r.components()));
  row(QStringLiteral("Loops"), num(r.loops()));
  // has_mesh: a closed mesh (inside and outside are defined); mesh_attached:
  // any mesh, whose distances and sections the server measures even open.
  const bool any_mesh = r.has_mesh() || r.mesh_attached();
  const QString open_mesh = QStringLiteral("the mesh is open: inside/outside is not defined");
  const QString no_mesh = QStringLiteral("no mesh");
  row(QStringLiteral("Mesh"), r.has_mesh()        ? QStringLiteral("closed")
                              : r.mesh_attached() ? QStringLiteral("open (or not manifold)")
                                                  : no_mesh);
  row(QStringLiteral("Nodes outside the mesh"), r.has_mesh()        ? num(r.nodes_outside())
                                                : r.mesh_attached() ? open_mesh
                                                                    : no_mesh);
  if (r.mesh_attached()) {
    row(QStringLiteral("Distance to the surface (mean / largest)"),
        r.surface_distance_mean() < 0
            ? QStringLiteral("not measured")
            : QStringLiteral("%1 / %2 (node %3)")
                  .arg(QString::number(r.surface_distance_mean(), 'g', 6),
                       QString::number(r.surface_distance_max(), 'g', 6))
                  .arg(r.farthest_from_surface()));
  } else if (!any_mesh) {
    row(QStringLiteral("Distance to the surface (mean / largest)"), no_mesh);
  }
  row(QStringLiteral("Spurious candidates (end balls intersect)"), num(r.spurious_candidates()));
  row(QStringLiteral("Leaf balls intersecting other balls"), num(r.intersecting_leaf_balls()));
  row(QStringLiteral("Zero radii / non-finite radii"),
      QStringLiteral("%1 / %2").arg(r.zero_radii()).arg(r.non_finite_radii()));
  row(QStringLiteral("Duplicate positions"), num(r.duplicate_positions()));
  row(QStringLiteral("Total length"), QString::number(r.total_length(), 'g', 6));
  QString centeredness;
  if (r.centeredness() >= 0) {
    centeredness = QString::number(r.centeredness(), 'g', 4);
    if (r.centeredness_nodes() > 0)
      centeredness += QStringLiteral(" (largest %1, over %2 nodes)")
                          .arg(QString::number(r.max_centeredness(), 'g', 4))
                          .arg(r.centeredness_nodes());
  } else {
    centeredness = any_mesh ? QStringLiteral("no closed section found") : no_mesh;
  }
  row(QStringLiteral("Centeredness (mean offset / section radius)"), centeredness);
  if (r.typed()) {
    // A typed neuron: each component should have one soma.
    row(QStringLiteral("Somas (groups of type-1 nodes)"), num(std::uint64_t(r.somas_size())));
    row(QStringLiteral("Components without a soma / with several"),
        QStringLiteral("%1 / %2")
            .arg(r.components_without_soma_size())
            .arg(r.components_with_several_somas_size()));
  }
  html += QStringLiteral("</table>");
  text->setHtml(html);
  layout->addWidget(text);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
  std::vector<std::uint64_t> outside(r.outside_nodes().begin(), r.outside_nodes().end());
  std::vector<LinkPair> spurious;
  for (const v1::Link& l : r.spurious_branches()) spurious.push_back({l.a(), l.b()});
  if (!outside.empty()) {
    auto* b =
        buttons->addButton(QStringLiteral("Select nodes outside"), QDialogButtonBox::ActionRole);
    connect(b, &QPushButton::clicked, this, [this, outside] { emit selectNodes(outside); });
  }
  if (r.mesh_attached() && r.surface_distance_max() > 0) {
    const std::uint64_t farthest = r.farthest_from_surface();
    auto* b = buttons->addButton(QStringLiteral("Select farthest from surface"),
                                 QDialogButtonBox::ActionRole);
    b->setToolTip(QStringLiteral("Node %1, the farthest from the mesh's surface").arg(farthest));
    connect(b, &QPushButton::clicked, this, [this, farthest] { emit selectNodes({farthest}); });
  }
  std::vector<std::uint64_t> somas(r.somas().begin(), r.somas().end());
  std::vector<std::uint64_t> unsettled(r.components_without_soma().begin(),
                                       r.components_without_soma().end());
  unsettled.insert(unsettled.end(), r.components_with_several_somas().begin(),
                   r.components_with_several_somas().end());
  if (!somas.empty()) {
    auto* b = buttons->addButton(QStringLiteral("Select somas"), QDialogButtonBox::ActionRole);
    b->setToolTip(QStringLiteral("Each soma by its node of largest radius"));
    connect(b, &QPushButton::clicked, this, [this, somas] { emit selectNodes(somas); });
  }
  if (!unsettled.empty()) {
    auto* b = buttons->addButton(QStringLiteral("Select components to check"),
                                 QDialogButtonBox::ActionRole);
    b->setToolTip(QStringLiteral(
        "The components without a soma or with several, each by its smallest node id"));
    connect(b, &QPushButton::clicked, this, [this, unsettled] { emit selectNodes(unsettled); });
  }
  if (!spurious.empty()) {
    auto* b = buttons->addButton(QStringLiteral("Select spurious branches"),
                                 QDialogButtonBox::ActionRole);
    connect(b, &QPushButton::clicked, this, [this, spurious] { emit selectBranches(spurious); });
  }
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addWidget(buttons);
  resize(520, 440);
}

QString CheckDialog::text() const { return text_->toPlainText(); }

// ---------------------------------------------------------------- shortcuts

namespace {
struct Gesture {
  const char* what;
  const char* how;
};
const Gesture kGestures[] = {
    {"Select a node (node mode) or branch (branch mode)",
     "left click; Shift+click adds, Ctrl+click toggles"},
    {"Rubber-band selection", "left drag on empty space; Shift adds, Ctrl removes"},
    {"Orbit", "right drag (or Alt + left drag)"},
    {"Pan", "middle drag (or Shift + right drag)"},
    {"Zoom", "mouse wheel, towards the cursor"},
    {"Move / rotate the selection", "W or E, then drag an arrow, the centre square or a ring"},
};
}  // namespace

QString ShortcutTableMarkdown() {
  QString md = QStringLiteral("| action | key | menu | what it does |\n|---|---|---|---|\n");
  for (const ActionSpec& a : ActionCatalog()) {
    if (a.shortcut.isEmpty()) continue;
    QString label = a.label;
    label.remove(QStringLiteral("..."));
    QString key = QKeySequence(a.shortcut).toString(QKeySequence::NativeText);
    key.replace(QStringLiteral("|"), QStringLiteral("\\|"));
    md += QStringLiteral("| %1 | `%2` | %3 | %4 |\n").arg(label, key, a.menu, a.tip);
  }
  md += QStringLiteral("\n| gesture | mouse |\n|---|---|\n");
  for (const Gesture& g : kGestures)
    md += QStringLiteral("| %1 | %2 |\n").arg(QString::fromUtf8(g.what), QString::fromUtf8(g.how));
  return md;
}

ShortcutsDialog::ShortcutsDialog(QWidget* parent) : QDialog(parent) {
  setWindowTitle(QStringLiteral("Shortcuts and gestures"));
  setObjectName(QStringLiteral("dialog.shortcuts"));
  auto* table = new QTableWidget(0, 3);
  table->setHorizontalHeaderLabels(
      {QStringLiteral("Key"), QStringLiteral("Action"), QStringLiteral("What it does")});
  table->verticalHeader()->hide();
  table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  auto add = [&](const QString& key, const QString& action, const QString& tip) {
    int row = table->rowCount();
    table->insertRow(row);
    table->setItem(row, 0, new QTableWidgetItem(key));
    table->setItem(row, 1, new QTableWidgetItem(action));
    table->setItem(row, 2, new QTableWidgetItem(tip));
  };
  for (const Gesture& g : kGestures)
    add(QString::fromUtf8(g.how), QString::fromUtf8(g.what), QString());
  for (const ActionSpec& a : ActionCatalog()) {
    if (a.shortcut.isEmpty()) continue;
    QString label = a.label;
    label.remove(QStringLiteral("..."));
    QString scope = a.scope == ActionScope::kNodeMode     ? QStringLiteral(" (node mode)")
                    : a.scope == ActionScope::kBranchMode ? QStringLiteral(" (branch mode)")
                                                          : QString();
    add(QKeySequence(a.shortcut).toString(QKeySequence::NativeText), label + scope, a.tip);
  }
  table->resizeColumnsToContents();
  table->horizontalHeader()->setStretchLastSection(true);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(table);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addWidget(buttons);
  resize(760, 560);
}

}  // namespace skeletonlab::desktop
