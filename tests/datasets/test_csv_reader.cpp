// CSV reader on small fixtures in tests/data: good files parse; each broken file's error names
// FILE:LINE (1-based; header = line 1 unless preamble lines precede it).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "experiments/datasets/csv_reader.hpp"

namespace ds = imubench::datasets;

namespace {
std::string fixture(const std::string& name) { return std::string(IMUBENCH_SOURCE_DIR) + "/tests/data/" + name; }

// Runs f, expects a std::runtime_error whose message starts with "FILE:LINE:" and contains `what`.
template <typename F>
void expect_error_at(F&& f, const std::string& file, int line, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no error thrown; expected " << file << ":" << line << ": " << what;
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    const std::string prefix = fixture(file) + ":" + std::to_string(line) + ": ";
    EXPECT_EQ(msg.rfind(prefix, 0), 0u) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}
}  // namespace

TEST(CsvReader, ReadsHeaderAndNumericColumnsExactly) {
  const auto t = ds::CsvTable::read(fixture("generic_good.csv"));
  ASSERT_EQ(t.cols(), 13u);
  ASSERT_EQ(t.rows(), 4u);
  EXPECT_EQ(t.header_line(), 1u);
  EXPECT_EQ(t.line_of_row(0), 2u);
  const auto temp = t.numeric("temp_c");
  EXPECT_DOUBLE_EQ(temp[3], 25.3);
  EXPECT_EQ(t.text("label")[2], "x_rot");  // quoted field unquoted
}

TEST(CsvReader, QuotingEscapesMultilineAndCrlfFollowRfc4180) {
  const auto t = ds::CsvTable::read(fixture("quoted_crlf.csv"));
  ASSERT_EQ(t.rows(), 3u);  // the trailing blank line is skipped
  EXPECT_EQ(t.field(0, 0), "a, b");
  EXPECT_EQ(t.field(0, 2), "say \"hi\"");
  EXPECT_EQ(t.field(1, 0), "multi\nline");
  EXPECT_EQ(t.line_of_row(2), 5u);  // the multi-line record spans lines 3-4
  const auto v = t.numeric("value");
  EXPECT_DOUBLE_EQ(v[2], 3.5);
  EXPECT_EQ(t.field(2, 2), "");
}

TEST(CsvReader, SemicolonPreambleAndTrailingDelimiter) {
  ds::CsvOptions o;
  o.delimiter = ';';
  o.skip_lines = 1;
  o.allow_trailing_delimiter = true;
  const auto t = ds::CsvTable::read(fixture("rig_good.csv"), o);
  EXPECT_EQ(t.header_line(), 2u);
  ASSERT_EQ(t.cols(), 13u);
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_EQ(t.numeric("Angle")[1], 48.0);
  EXPECT_EQ(t.numeric("Hy")[0], -255.0);
}

TEST(CsvReader, WhitespaceWithoutHeaderNamesColumns) {
  ds::CsvOptions o;
  o.whitespace = true;
  o.has_header = false;
  o.column_names = {"t", "x", "y", "z"};
  const auto t = ds::CsvTable::read(fixture("whitespace_txt.txt"), o);
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_DOUBLE_EQ(t.numeric("z")[1], 36437.0);
  EXPECT_DOUBLE_EQ(t.numeric("t")[0], 0.02984);
}

TEST(CsvReader, MissingColumnNamesHeaderLine) {
  const auto t = ds::CsvTable::read(fixture("broken_missing_column.csv"));
  expect_error_at([&] { (void)t.numeric("gyr_z"); }, "broken_missing_column.csv", 1, "missing column \"gyr_z\"");
}

TEST(CsvReader, NonNumericFieldNamesItsLine) {
  const auto t = ds::CsvTable::read(fixture("broken_non_numeric.csv"));
  expect_error_at([&] { (void)t.numeric("gyr_y"); }, "broken_non_numeric.csv", 4, "non-numeric field \"abc\"");
}

TEST(CsvReader, QuotedCommaIsNotANumber) {
  const auto t = ds::CsvTable::read(fixture("broken_quoted_number.csv"));
  expect_error_at([&] { (void)t.numeric("acc_x"); }, "broken_quoted_number.csv", 3, "non-numeric field \"0,5\"");
}

TEST(CsvReader, WrongFieldCountNamesItsLine) {
  expect_error_at([] { (void)ds::CsvTable::read(fixture("broken_field_count.csv")); }, "broken_field_count.csv", 3,
                  "expected 7 fields as in the header, found 6");
  ds::CsvOptions o;
  o.delimiter = ';';
  o.skip_lines = 1;
  o.allow_trailing_delimiter = true;
  expect_error_at([&] { (void)ds::CsvTable::read(fixture("rig_broken_short_row.csv"), o); }, "rig_broken_short_row.csv", 4,
                  "expected 13 fields");
  ds::CsvOptions w;
  w.whitespace = true;
  w.has_header = false;
  expect_error_at([&] { (void)ds::CsvTable::read(fixture("whitespace_broken.txt"), w); }, "whitespace_broken.txt", 2,
                  "expected 4 fields as in the first row, found 3");
}

TEST(CsvReader, EmptyFileIsLine1Error) {
  expect_error_at([] { (void)ds::CsvTable::read(fixture("empty.csv")); }, "empty.csv", 1, "empty file");
}

TEST(CsvReader, UnterminatedQuoteNamesRecordStart) {
  expect_error_at([] { (void)ds::CsvTable::read(fixture("broken_unterminated.csv")); }, "broken_unterminated.csv", 2,
                  "unterminated quoted field");
}

TEST(CsvReader, MissingFileNamesPath) {
  try {
    (void)ds::CsvTable::read(fixture("does_not_exist.csv"));
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist.csv: cannot open file"), std::string::npos) << e.what();
  }
}

TEST(CsvReader, ParseDoubleAcceptsSignNanAndRejectsJunk) {
  double x = 0;
  EXPECT_TRUE(ds::parse_double(" +1.5e3 ", x));
  EXPECT_EQ(x, 1500.0);
  EXPECT_TRUE(ds::parse_double("nan", x));
  EXPECT_TRUE(std::isnan(x));
  EXPECT_FALSE(ds::parse_double("1.5x", x));
  EXPECT_FALSE(ds::parse_double("", x));
  EXPECT_FALSE(ds::parse_double("1 2", x));
}

TEST(CsvReader, EmptyAsNanOption) {
  ds::CsvOptions o;
  o.empty_as_nan = true;
  const auto t = ds::CsvTable::parse("a,b\n1,\n", "mem.csv", o);
  EXPECT_TRUE(std::isnan(t.numeric("b")[0]));
  const auto strict = ds::CsvTable::parse("a,b\n1,\n", "mem.csv");
  try {
    (void)strict.numeric("b");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("mem.csv:2: column \"b\": empty field", 0), 0u) << e.what();
  }
}
