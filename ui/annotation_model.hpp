#pragma once
// The run's annotations: instant markers (end == start) and ranges, with an editable label and
// category. A table model so the list dock edits it directly; plots read it to draw markers.

#include <QAbstractTableModel>
#include <QJsonDocument>
#include <QString>
#include <vector>

namespace sd::ui {

struct Annotation {
  double start_s = 0.0;
  double end_s = 0.0;  // == start_s for an instant marker
  QString label;
  QString category;
  quint64 id = 0;  // stable over edits (the run journal refers to it); AnnotationModel::add assigns it
  bool isRange() const { return end_s > start_s; }
};

class AnnotationModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  enum Column { kStart, kEnd, kLabel, kCategory, kColumnCount };
  using QAbstractTableModel::QAbstractTableModel;

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  bool setData(const QModelIndex& index, const QVariant& value, int role) override;
  QVariant headerData(int section, Qt::Orientation orientation, int role) const override;
  Qt::ItemFlags flags(const QModelIndex& index) const override;

  // Returns the new row. An id of 0 gets the next free one; a given id (a reopened run) is kept.
  int add(const Annotation& a);
  // The row of annotation `id`, or -1.
  int rowOf(quint64 id) const;
  void remove(int row);
  void clear();
  const std::vector<Annotation>& items() const { return items_; }

  // {"annotations": [{"start_s", "end_s", "label", "category"}...]}
  QJsonDocument toJson() const;
  bool fromJson(const QJsonDocument& doc);

 private:
  std::vector<Annotation> items_;
  quint64 next_id_ = 1;
};

}  // namespace sd::ui
