#include <gtest/gtest.h>

#include "core/io/dmu_file_reader.hpp"
#include "core/io/reader_factory.hpp"
#include "tests/io/dmu_test_stream.hpp"
#include "tests/io/read_all.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {
std::string writeBytes(const std::string& name, const std::vector<std::uint8_t>& b) {
  return test::writeFile(name, std::string(b.begin(), b.end()));
}
using test::readAll;
}  // namespace

TEST(DmuFileReader, ReadsARecordingAndReportsByteOffsets) {
  auto bytes = test::testStream(0, 300);  // 1.45 s: longer than the sign check's window
  bytes[100 * 18 + 17] ^= 0x01;
  const auto path = writeBytes("rec.dmu", bytes);
  ReaderOptions o;
  o.format = "dmu";
  std::string error;
  auto r = openReader(path, o, error);
  ASSERT_TRUE(r) << error;
  const auto s = readAll(*r);
  EXPECT_EQ(s.size(), 299u);
  EXPECT_FALSE(r->stoppedOnError());
  ASSERT_EQ(r->problems().count(), 1u);
  EXPECT_EQ(r->problems().kept()[0].message().rfind(path + ": byte 1800: bad checksum", 0), 0u)
      << r->problems().kept()[0].message();
  ASSERT_EQ(r->warnings().count(), 1u);  // the lost packet
  EXPECT_EQ(r->warnings().kept()[0].message(),
            path + ": byte 1818: about 1 packets lost: timer step 12230 counts = 9.662 ms");
}

TEST(DmuFileReader, StopPolicyDeliversOnlySamplesBeforeTheFirstBadByte) {
  auto bytes = test::testStream(0, 50);
  bytes[20 * 18 + 3] ^= 0x01;
  DmuFileReader r(writeBytes("stop.dmu", bytes), DmuDecoder::Options{}, ErrorPolicy::StopAtFirst);
  const auto s = readAll(r);
  EXPECT_EQ(s.size(), 20u);
  EXPECT_TRUE(r.stoppedOnError());
  EXPECT_EQ(r.problems().count(), 1u);
}

TEST(DmuFileReader, WarnsWhenALevelUnitContradictsTheSignConvention) {
  // The test packets read +1 g on z (Crossbow sign). Taking them as specific force says "upside down".
  DmuDecoder::Options o;
  o.negate_accel = false;
  DmuFileReader r(writeBytes("sign.dmu", test::testStream(0, 200)), o);
  EXPECT_EQ(readAll(r).size(), 200u);
  ASSERT_EQ(r.warnings().count(), 1u);
  EXPECT_NE(r.warnings().kept()[0].message().find(
                "are still and level but specific force z is +9.807 m/s^2 (an upright level unit reads -9.807) "
                "with accelerations taken as specific force: the unit is upside down or the sign convention is "
                "wrong (see --accel-sign)"),
            std::string::npos)
      << r.warnings().kept()[0].message();
  DmuFileReader good(writeBytes("sign_ok.dmu", test::testStream(0, 200)), DmuDecoder::Options{});
  readAll(good);
  EXPECT_TRUE(good.warnings().empty());
}

TEST(DmuFileReader, MissingFile) {
  DmuFileReader r(test::scratchPath("none.dmu"), DmuDecoder::Options{});
  ImuSample s;
  EXPECT_FALSE(r.next(s));
  EXPECT_TRUE(r.stoppedOnError());
  EXPECT_EQ(r.problems().kept()[0].message(), test::scratchPath("none.dmu") + ": byte 0: cannot open file");
}
