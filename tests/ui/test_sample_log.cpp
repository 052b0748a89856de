// SampleLog: a serial session's samples, shared with a re-run or an export instead of copied. What must
// hold: a view is the log's own storage (no copy), it keeps its samples unchanged and readable while the
// log grows past the sizes where a vector would have moved (a reader on another thread sees every
// value written before the view was taken), and it outlives the log being replaced by a new session's.
#include <QTest>
#include <atomic>
#include <thread>
#include <vector>

#include "ui/sample_log.hpp"

using sd::ImuSample;
using sd::ui::SampleLog;
using sd::ui::SharedSamples;

namespace {

ImuSample sampleAt(std::size_t k) {
  ImuSample s;
  s.time_s = static_cast<double>(k) / 207.0;
  s.dt_s = 1.0 / 207.0;
  s.dtheta_rad = Eigen::Vector3d(static_cast<double>(k), -1.0, 2.0);
  s.raw[7] = static_cast<std::int32_t>(k);
  return s;
}

void appendRange(SampleLog& log, std::size_t from, std::size_t to) {
  std::vector<ImuSample> batch;  // 20 ms batches, as the live worker delivers them
  for (std::size_t k = from; k < to; k += 4) {
    batch.clear();
    for (std::size_t j = k; j < std::min(k + 4, to); ++j) batch.push_back(sampleAt(j));
    QCOMPARE(log.append(batch), batch.size());
  }
}

// Every sample of the view is the one written at its index.
bool intact(const SharedSamples& v) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (v[k].raw[7] != static_cast<std::int32_t>(k) || v[k].dtheta_rad.x() != static_cast<double>(k)) return false;
  return true;
}

}  // namespace

class SampleLogTest : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void viewSharesTheStorageAndSurvivesGrowth() {
    auto log = SampleLog::create();
    appendRange(*log, 0, 1000);
    const SharedSamples early = log->snapshot();
    QCOMPARE(early.size(), std::size_t{1000});
    // 300k samples (24 min at 207 Hz) cross 2^18: a std::vector would have moved several times.
    appendRange(*log, 1000, 300000);
    const SharedSamples later = log->snapshot();
    QCOMPARE(later.size(), std::size_t{300000});
    QCOMPARE(early.size(), std::size_t{1000});  // a view is a prefix frozen at its size
    QVERIFY(intact(early));
    QVERIFY(intact(later));
    // No copy: both views are the log's storage (StableArray's mapped case; the heap fallback copies,
    // which this machine does not need).
    QCOMPARE(early.data(), later.data());
  }

  void readerOnAnotherThreadWhileTheLogGrows() {
    auto log = SampleLog::create();
    appendRange(*log, 0, 50000);
    const SharedSamples view = log->snapshot();
    std::atomic<bool> ok{false};
    std::thread reader([&] {
      bool all = true;
      for (int pass = 0; pass < 20; ++pass) all = all && intact(view);
      ok = all;
    });
    appendRange(*log, 50000, 400000);  // meanwhile the session goes on
    reader.join();
    QVERIFY(ok.load());
    QCOMPARE(log->size(), std::size_t{400000});
  }

  void viewOutlivesItsLog() {
    auto log = SampleLog::create();
    appendRange(*log, 0, 5000);
    const SharedSamples view = log->snapshot();
    log = SampleLog::create();  // a new session starts while an export still reads the old one
    QCOMPARE(view.size(), std::size_t{5000});
    QVERIFY(intact(view));
    QCOMPARE(log->size(), std::size_t{0});
  }

  void emptyViewIsGivenButEmpty() {
    const SharedSamples none;
    QVERIFY(!none);  // "no samples given": the worker then reads the file
    const SharedSamples empty = SampleLog::create()->snapshot();
    QVERIFY(static_cast<bool>(empty));
    QVERIFY(empty.empty());
  }

  void copyOfIsIndependent() {
    std::vector<ImuSample> v{sampleAt(0), sampleAt(1), sampleAt(2)};
    const SharedSamples c = SharedSamples::copyOf(v);
    v[1].raw[7] = 99;
    QCOMPARE(c.size(), std::size_t{3});
    QVERIFY(intact(c));
  }
};

QTEST_GUILESS_MAIN(SampleLogTest)
#include "test_sample_log.moc"
