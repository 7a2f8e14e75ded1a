#include "model/io/csv.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace yawlab {
namespace {

using test::Contains;
using test::ErrorOf;
using test::RuntimeErrorOf;

// The message ParseCsvText gives for `text` read as "trace.csv".
std::string CsvError(const std::string& text, const std::string& time_column = "t_s") {
  return ErrorOf([&] { ParseCsvText(text, "trace.csv", time_column); });
}

TEST(ReadCsvTest, ReadsAFileWithEmptyCellsAsNaN) {
  const std::string path = ::testing::TempDir() + "csv_test_" + std::to_string(::getpid()) + ".csv";
  std::ofstream(path) << "t_s, steer_sw_deg ,rho\r\n0,0,\r\n0.01,1.5,0.25\r\n0.02,-3e-1,\r\n\n";
  const CsvTable table = ReadCsv(path);
  std::remove(path.c_str());
  EXPECT_EQ(table.file, path);
  ASSERT_EQ(table.columns, (std::vector<std::string>{"t_s", "steer_sw_deg", "rho"}));
  ASSERT_EQ(table.rows.size(), 3u);
  EXPECT_EQ(table.rows[1][1], 1.5);
  EXPECT_EQ(table.rows[2][1], -0.3);
  EXPECT_TRUE(std::isnan(table.rows[0][2]));
  EXPECT_EQ(table.rows[1][2], 0.25);
  EXPECT_EQ(table.ColumnIndex("steer_sw_deg"), 1);
  EXPECT_EQ(table.ColumnIndex("absent"), -1);
  EXPECT_EQ(table.Column("t_s"), (std::vector<double>{0.0, 0.01, 0.02}));
}

TEST(ReadCsvTest, MissingFile) {
  const std::string message = ErrorOf([] { ReadCsv("/nonexistent/trace.csv"); });
  EXPECT_TRUE(Contains(message, "/nonexistent/trace.csv: cannot open file"));
}

TEST(ReadCsvTest, DirectoryIsNotAFile) {
  EXPECT_TRUE(
      Contains(ErrorOf([] { ReadCsv("/tmp"); }), "/tmp: cannot read file (it is a directory)"));
}

TEST(ReadCsvTest, ColumnWithAnEmptyCellNamesTheLine) {
  const CsvTable table = ParseCsvText("t_s,rho\n0,1\n1,\n2,3\n", "trace.csv");
  EXPECT_TRUE(
      Contains(ErrorOf([&] { table.Column("rho"); }), "trace.csv:3: column 'rho': empty cell"));
  EXPECT_TRUE(Contains(ErrorOf([&] { table.Column("mu"); }),
                       "trace.csv: no column 'mu' (the columns are: t_s, rho)"));
}

TEST(ReadCsvTest, EmptyFileAndHeaderOnly) {
  EXPECT_TRUE(Contains(CsvError(""), "trace.csv: empty file"));
  EXPECT_TRUE(Contains(CsvError("\n\n"), "trace.csv: empty file"));
  EXPECT_TRUE(Contains(CsvError("t_s,vx_mps\n"), "trace.csv: no data rows after the header"));
}

TEST(ReadCsvTest, ShortAndLongRowsNameTheLine) {
  EXPECT_TRUE(Contains(CsvError("t_s,a,b\n0,1,2\n1,2\n"),
                       "trace.csv:3: 2 fields, but the header has 3 columns"));
  EXPECT_TRUE(Contains(CsvError("t_s,a,b\n0,1,2\n1,2,3,\n"),
                       "trace.csv:3: 4 fields, but the header has 3 columns"));
  EXPECT_TRUE(Contains(CsvError("t_s,a\n0,1\n\n1,2\n"), "trace.csv:3: blank line"));
}

TEST(ReadCsvTest, NanAndInfCellsAreErrors) {
  EXPECT_TRUE(Contains(CsvError("t_s,mu\n0,0.9\n1,nan\n"),
                       "trace.csv:3: column 'mu': 'nan' is not a finite number"));
  EXPECT_TRUE(Contains(CsvError("t_s,mu\n0,inf\n"),
                       "trace.csv:2: column 'mu': 'inf' is not a finite number"));
  EXPECT_TRUE(Contains(CsvError("t_s,mu\n0,-Infinity\n"), "trace.csv:2: column 'mu'"));
  EXPECT_TRUE(Contains(CsvError("t_s,mu\n0,1e999\n"),
                       "trace.csv:2: column 'mu': '1e999' is not a finite number"));
}

TEST(ReadCsvTest, NonNumericCellsAreErrors) {
  EXPECT_TRUE(Contains(CsvError("t_s,vx_mps\n0,22.2\n0.01,22.1abc\n"),
                       "trace.csv:3: column 'vx_mps': expected a number, got '22.1abc'"));
  EXPECT_TRUE(Contains(CsvError("t_s,vx_mps\n0,1;2\n"), "trace.csv:2: column 'vx_mps'"));
  EXPECT_TRUE(Contains(CsvError("t_s,vx_mps\n0,0x10\n"), "trace.csv:2: column 'vx_mps'"));
  EXPECT_TRUE(Contains(CsvError("t_s,vx_mps\n0,\"1\"\n"), "trace.csv:2: column 'vx_mps'"));
  // A decimal comma splits the cell: the row then has too many fields.
  EXPECT_TRUE(Contains(CsvError("t_s,vx_mps\n0,22,5\n"), "trace.csv:2: 3 fields"));
}

TEST(ReadCsvTest, TimeMustStrictlyIncrease) {
  EXPECT_TRUE(Contains(CsvError("t_s,a\n0,1\n0.01,1\n0.01,1\n"),
                       "trace.csv:4: column 't_s': time 0.01 does not increase"));
  EXPECT_TRUE(Contains(CsvError("t_s,a\n0,1\n0.02,1\n0.01,1\n"), "trace.csv:4: column 't_s'"));
  EXPECT_TRUE(Contains(CsvError("t_s,a\n0,1\n,1\n"), "trace.csv:3: column 't_s': empty time cell"));
}

TEST(ReadCsvTest, MissingTimeColumn) {
  EXPECT_TRUE(
      Contains(CsvError("time,a\n0,1\n"),
               "trace.csv:1: no time column 't_s' in the header (the columns are: time, a)"));
  EXPECT_TRUE(Contains(CsvError("time,a\n0,1\n", "time_s"), "no time column 'time_s'"));
  EXPECT_TRUE(Contains(CsvError("t_s;a\n0;1\n"), "the fields must be separated by commas"));
  // Without a time column to check, any numeric table reads.
  EXPECT_EQ(ParseCsvText("a,b\n2,1\n1,2\n", "table.csv", "").rows.size(), 2u);
}

TEST(ReadCsvTest, BadHeaders) {
  EXPECT_TRUE(
      Contains(CsvError("t_s,a,a\n0,1,2\n"), "trace.csv:1: header: column 'a' appears twice"));
  EXPECT_TRUE(Contains(CsvError("t_s,,a\n0,1,2\n"), "trace.csv:1: header: column 2 has no name"));
  EXPECT_TRUE(Contains(CsvError("0,1\n0.01,2\n"), "is the header row missing?"));
  // A byte-order mark and quoted names, as spreadsheets write them, are fine.
  const CsvTable table = ParseCsvText("\xEF\xBB\xBF\"t_s\",\"a\"\n0,1\n", "x.csv");
  EXPECT_EQ(table.columns, (std::vector<std::string>{"t_s", "a"}));
}

TEST(FormatCsvNumberTest, NineSignificantDigitsAndEmptyForNaN) {
  EXPECT_EQ(FormatCsvNumber(0.1), "0.1");
  EXPECT_EQ(FormatCsvNumber(22.2222222222), "22.2222222");
  EXPECT_EQ(FormatCsvNumber(-1.5e-12), "-1.5e-12");
  EXPECT_EQ(FormatCsvNumber(1280), "1280");
  EXPECT_EQ(FormatCsvNumber(std::numeric_limits<double>::quiet_NaN()), "");
  // What a writer prints, the reader reads back (to the 9 digits printed).
  const CsvTable table =
      ParseCsvText("t_s,x\n" + FormatCsvNumber(0.001) + "," + FormatCsvNumber(std::acos(-1.0)) +
                       "\n" + FormatCsvNumber(0.002) + "," +
                       FormatCsvNumber(std::numeric_limits<double>::quiet_NaN()) + "\n",
                   "x.csv");
  EXPECT_NEAR(table.rows[0][1], std::acos(-1.0), 1e-8);
  EXPECT_TRUE(std::isnan(table.rows[1][1]));
}

// The bytes of printf "%.9g" for every finite double: a spread of magnitudes, signs, zeros,
// subnormals, the extremes and infinities, and the near-ties of nine-digit rounding.
TEST(FormatCsvNumberTest, TheBytesOfPrintf) {
  using L = std::numeric_limits<double>;
  std::vector<double> values = {
      0.0,  -0.0,   1e-5,     1e-4,     0.0001234, 123456789.0,   1234567890.0,  1e15,
      1e16, 5e-324, L::min(), L::max(), -L::max(), L::infinity(), -L::infinity()};
  std::mt19937_64 random(7);
  for (int i = 0; i < 100000; ++i) {
    const uint64_t bits = random();
    double v = 0.0;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isnan(v)) values.push_back(v);
    values.push_back(std::ldexp(static_cast<double>(bits >> 11) * 0x1p-53, -30 + i % 60) *
                     (i % 2 ? -1.0 : 1.0));
    values.push_back(std::round(static_cast<double>(bits % 2000000) - 1000000.0) / 1000.0);
    // The hard cases of AppendCsvNumber's short path (model/io/csv_cells.cc), each with its
    // neighbours: ten-digit decimals ending in 5 (a tie at nine digits, for std::to_chars) and
    // values just below a power of ten (nine nines, rounding up to the next exponent).
    const double tie = static_cast<double>(1000000000 + bits % 9000000000 / 10 * 10 + 5) *
                       std::pow(10.0, static_cast<int>(bits >> 58) - 40);
    const double power = std::pow(10.0, static_cast<int>(bits % 61) - 30);
    for (const double near : {tie, power, power * 0.99999999949, power * 0.9999999995}) {
      values.push_back(near);
      values.push_back(std::nextafter(near, 0.0));
      values.push_back(std::nextafter(near, L::infinity()));
    }
  }
  for (const double v : values) {
    char expected[40];
    std::snprintf(expected, sizeof expected, "%.9g", v);
    ASSERT_EQ(FormatCsvNumber(v), expected) << "bits of the value: " << std::hexfloat << v;
  }
  std::string appended = "x";
  AppendCsvNumber(0.25, &appended);
  AppendCsvNumber(std::numeric_limits<double>::quiet_NaN(), &appended);
  EXPECT_EQ(appended, "x0.25");
}

}  // namespace
}  // namespace yawlab
