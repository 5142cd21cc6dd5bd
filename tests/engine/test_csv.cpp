#include <gtest/gtest.h>

#include <fmt/format.h>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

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

// append_num (fmt's compiled "{}") writes what fmt::format("{}") writes, for doubles of every
// exponent, subnormals, signed zeros and integers alike.
TEST(Csv, AppendNumEqualsFmtFormatOnAMillionRandomBitPatterns) {
  std::mt19937_64 rng(7);
  std::string out;
  for (int i = 0; i < 1000000; ++i) {
    const std::uint64_t bits = rng();
    double x = 0.0;
    std::memcpy(&x, &bits, sizeof x);
    if (i % 4 == 1) x = static_cast<double>(static_cast<std::int64_t>(bits >> 40)) / 1024.0;  // short decimals
    if (!std::isfinite(x)) continue;
    out.clear();
    append_num(out, x);
    ASSERT_EQ(out, fmt::format("{}", x)) << "bits " << bits;
  }
  out.clear();
  append_num(out, -0.0), append_num(out, NAN), append_num(out, -INFINITY);
  EXPECT_EQ(out, "-0nan-inf");
}

TEST(Csv, WrongFieldCountNamesFileAndLine) {
  try {
    parse_csv("a,b\n1,2\n3\n", "t.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "t.csv:3: expected 2 fields, found 1");
  }
}
