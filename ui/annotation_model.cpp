#include "ui/annotation_model.hpp"

#include <QJsonArray>
#include <QJsonObject>
#include <algorithm>

namespace sd::ui {

int AnnotationModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(items_.size());
}
int AnnotationModel::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : kColumnCount; }

QVariant AnnotationModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || (role != Qt::DisplayRole && role != Qt::EditRole)) return {};
  const Annotation& a = items_[static_cast<std::size_t>(index.row())];
  switch (index.column()) {
    case kStart: return role == Qt::EditRole ? QVariant(a.start_s) : QVariant(QString::number(a.start_s, 'f', 3));
    case kEnd:
      if (!a.isRange()) return role == Qt::EditRole ? QVariant(a.end_s) : QVariant(QStringLiteral("-"));
      return role == Qt::EditRole ? QVariant(a.end_s) : QVariant(QString::number(a.end_s, 'f', 3));
    case kLabel: return a.label;
    case kCategory: return a.category;
    default: return {};
  }
}

bool AnnotationModel::setData(const QModelIndex& index, const QVariant& value, int role) {
  if (!index.isValid() || role != Qt::EditRole) return false;
  Annotation& a = items_[static_cast<std::size_t>(index.row())];
  switch (index.column()) {
    case kLabel: a.label = value.toString(); break;
    case kCategory: a.category = value.toString(); break;
    case kStart:
    case kEnd: {
      bool ok = false;
      const double v = value.toDouble(&ok);
      if (!ok) return false;
      if (index.column() == kStart) {
        const bool was_range = a.isRange();
        a.start_s = v;
        if (!was_range || a.end_s < v) a.end_s = v;
      } else {
        if (v < a.start_s) return false;
        a.end_s = v;
      }
      break;
    }
    default: return false;
  }
  Q_EMIT dataChanged(index, index);
  return true;
}

QVariant AnnotationModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
  switch (section) {
    case kStart: return QStringLiteral("start [s]");
    case kEnd: return QStringLiteral("end [s]");
    case kLabel: return QStringLiteral("label");
    case kCategory: return QStringLiteral("category");
    default: return {};
  }
}

Qt::ItemFlags AnnotationModel::flags(const QModelIndex& index) const {
  return QAbstractTableModel::flags(index) | Qt::ItemIsEditable;
}

int AnnotationModel::add(const Annotation& a) {
  const int row = rowCount();
  Annotation item = a;
  if (item.id == 0) item.id = next_id_;
  next_id_ = std::max(next_id_, item.id + 1);
  beginInsertRows({}, row, row);
  items_.push_back(item);
  endInsertRows();
  return row;
}

int AnnotationModel::rowOf(quint64 id) const {
  for (std::size_t i = 0; i < items_.size(); ++i)
    if (items_[i].id == id) return static_cast<int>(i);
  return -1;
}

void AnnotationModel::remove(int row) {
  if (row < 0 || row >= rowCount()) return;
  beginRemoveRows({}, row, row);
  items_.erase(items_.begin() + row);
  endRemoveRows();
}

void AnnotationModel::clear() {
  beginResetModel();
  items_.clear();
  endResetModel();
}

QJsonDocument AnnotationModel::toJson() const {
  QJsonArray list;
  for (const Annotation& a : items_) {
    QJsonObject o;
    o[QStringLiteral("start_s")] = a.start_s;
    o[QStringLiteral("end_s")] = a.end_s;
    o[QStringLiteral("label")] = a.label;
    o[QStringLiteral("category")] = a.category;
    list.append(o);
  }
  QJsonObject root;
  root[QStringLiteral("annotations")] = list;
  return QJsonDocument(root);
}

bool AnnotationModel::fromJson(const QJsonDocument& doc) {
  if (!doc.isObject()) return false;
  const QJsonValue v = doc.object().value(QStringLiteral("annotations"));
  if (!v.isArray()) return false;
  beginResetModel();
  items_.clear();
  for (const QJsonValue& e : v.toArray()) {
    const QJsonObject o = e.toObject();
    Annotation a;
    a.start_s = o.value(QStringLiteral("start_s")).toDouble();
    a.end_s = std::max(a.start_s, o.value(QStringLiteral("end_s")).toDouble(a.start_s));
    a.label = o.value(QStringLiteral("label")).toString();
    a.category = o.value(QStringLiteral("category")).toString();
    a.id = next_id_++;
    items_.push_back(a);
  }
  endResetModel();
  return true;
}

}  // namespace sd::ui
