#include <gtest/gtest.h>

#include <cmath>

#include "experiments/engine/csv.hpp"

using namespace imubench::engine;

TEST(Csv, QuotesOnlyWhenNeededAndRoundTrips) {
  const std::vector<std::string> f{"plain", "a,b", "say \"hi\"", "two\nlines", ""};
  const std::string line = csv_line(f);
  EXPECT_EQ(line, "plain,\"a,b\",\"say \"\"hi\"\"\",\"two\nlines\",\n");
  const CsvTable t = parse_csv("h1,h2,h3,h4,h5\n" + line, "x.csv");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0], f);
}

TEST(Csv, NumbersUseTheShortestRoundTripForm) {
  EXPECT_EQ(fmt_num(0.1), "0.1");
  EXPECT_EQ(fmt_num(1e-7), "1e-07");
  EXPECT_EQ(fmt_num(NAN), "nan");
  const double x = 0.1 + 0.2;
  EXPECT_EQ(std::stod(fmt_num(x)), x);
}

TEST(Csv, WrongFieldCountNamesFileAndLine) {
  try {
    parse_csv("a,b\n1,2\n3\n", "t.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "t.csv:3: expected 2 fields, found 1");
  }
}
