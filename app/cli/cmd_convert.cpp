// strapdown convert: any supported input -> decoded samples as a table (or another sample format).

#include <cstdio>
#include <ostream>

#include "app/cli/args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/input_options.hpp"
#include "app/cli/output_check.hpp"
#include "core/io/reader_factory.hpp"
#include "core/io/sample_writer.hpp"

namespace sd::cli {

namespace {
const char* kHelp = R"(usage: strapdown convert INPUT --output FILE [options]

Decodes an IMU file (GyroView log, delimited text, increments, raw DMU bytes) and writes one row per
good sample, in SI units, body frame FRD, accelerations as specific force:
  time_s,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2,temperature_c,flags
flags: 1 gap before the sample, 2 reached after a resync, 4 out of order, 8 interval from host time,
16 rates from the source, 32 raw counts present. Rejected input is reported on stderr with file and
line or byte offset.

options:
  --output FILE        where to write ('-' for stdout; required)
  --to FORMAT          csv (default), gyroview, increments or dmu (dmu uses --rate-range/--accel-range)
)";

const char* kExamples = R"(
examples:
  strapdown convert meter_x_1_back.txt --output samples.csv
  strapdown convert session.dmu --format dmu --rate-range 100 --accel-range 2 --output samples.csv
  strapdown convert log.txt --format csv --columns "t [ms],gx [deg/s],gy [deg/s],gz [deg/s],ax [g],ay [g],az [g]" \
      --output -
  strapdown convert samples.csv --to dmu --output replay.dmu

exit codes: 0 done, 1 unreadable input (or --on-error stop hit), unwritable output or an output that
is an input (nothing is written then), 2 usage error
(unknown format or option).
)";

int runConvert(const std::vector<std::string>& argv, Io io) {
  const Args args(argv, withInputOptions({"output", "to"}), {"help"});
  if (args.flag("help")) {
    io.out << kHelp << '\n' << kInputOptionsHelp << kExamples;
    return kExitOk;
  }
  if (args.positional().size() != 1) throw UsageError("expected exactly one INPUT file");
  const std::string input = args.positional()[0];
  const std::string output = args.required("output");
  const ReaderOptions ro = readerOptionsFrom(args);
  WriterOptions wo;
  wo.format = args.value("to").value_or("csv");
  wo.g_m_s2 = ro.g_m_s2;
  wo.rate_range_deg_s = ro.rate_range_deg_s;
  wo.accel_range_g = ro.accel_range_g;
  wo.header_comments = {"converted by strapdown convert from " + input};
  if (wo.format == "csv" || wo.format == "gyroview") wo.header_comments.clear();  // keep the header first
  bool known = false;
  for (const auto& n : writerFormatNames()) known |= n == wo.format;
  if (!known) throw UsageError("--to: expected csv, gyroview, increments or dmu, got '" + wo.format + "'");

  if (const int rc = refuseUnsafeOutputs("convert", {input}, {{"--output", output, false}}, io); rc >= 0) return rc;

  std::string error;
  auto reader = openReader(input, ro, error);
  if (!reader) {
    io.err << "strapdown convert: " << error << '\n';
    return error.rfind("unknown format", 0) == 0 ? kExitUsage : kExitInput;
  }
  auto writer = openWriter(output, wo, error);
  if (!writer) {
    io.err << "strapdown convert: " << error << '\n';
    return kExitInput;
  }
  ImuSample s;
  std::uint64_t n = 0;
  double first_s = 0.0, last_s = 0.0;
  bool write_ok = true;
  while (write_ok && reader->next(s)) {
    if (n == 0) first_s = s.time_s - s.dt_s;
    last_s = s.time_s;
    write_ok = writer->write(s);
    ++n;
  }
  printReaderMessages(io.err, "strapdown convert", *reader);
  // A failure leaves no output: the writer is dropped uncommitted (core/io/output_file.hpp).
  if (reader->stoppedOnError()) return kExitInput;
  if (n == 0) {
    io.err << "strapdown convert: " << input << ": no samples\n";
    return kExitInput;
  }
  if (!write_ok || !writer->close()) {
    io.err << "strapdown convert: " << writer->error() << '\n';
    return kExitInput;
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "converted    %llu samples over %.3f s, %llu rejected, %llu warnings\n",
                static_cast<unsigned long long>(n), last_s - first_s,
                static_cast<unsigned long long>(reader->problems().count()),
                static_cast<unsigned long long>(reader->warnings().count()));
  (output == "-" ? io.err : io.out) << buf;
  return kExitOk;
}

}  // namespace

STRAPDOWN_COMMAND("convert", "decode any supported IMU file into a table of samples (or another format)",
                  runConvert);

}  // namespace sd::cli
