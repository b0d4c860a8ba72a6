#include "undulate/core/error.hpp"

#include <limits>

#include <gtest/gtest.h>

namespace undulate {
namespace {

// Numbers in messages are compact at any magnitude: std::to_string(1e308) is 309 digits and
// ".000000" (an optimize failure had printed one; probe finding), and loses a small number.
TEST(FormatNumber, CompactAtAnyMagnitude) {
  EXPECT_EQ(format_number(1e308), "1e+308");
  EXPECT_EQ(format_number(-1e308), "-1e+308");
  EXPECT_EQ(format_number(62.711755), "62.711755");
  EXPECT_EQ(format_number(8.0000001), "8.0000001");  // not rounded onto a bound of 8
  EXPECT_EQ(format_number(1000000.4), "1000000.4");
  EXPECT_EQ(format_number(2.0 / 3.0), "0.666667");  // a computed value
  EXPECT_EQ(format_number(0.25), "0.25");
  EXPECT_EQ(format_number(8.0), "8");
  EXPECT_EQ(format_number(3.5e-7), "3.5e-07");
  EXPECT_EQ(format_number(0.0), "0");
  EXPECT_EQ(format_number(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(format_number(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_LE(format_number(-std::numeric_limits<double>::max()).size(), 13u);
}

TEST(FailureOf, ReturnsWhatTheWorkThrew) {
  int runs = 0;
  EXPECT_EQ(failure_of([&] { ++runs; }), nullptr);
  const auto failure = failure_of([&] {
    ++runs;
    throw InputError("tracks.csv, line 4: no x");
  });
  EXPECT_EQ(runs, 2);
  ASSERT_NE(failure, nullptr);
  EXPECT_THROW(
      {
        try {
          std::rethrow_exception(failure);
        } catch (const InputError& error) {
          EXPECT_STREQ(error.what(), "tracks.csv, line 4: no x");
          throw;
        }
      },
      InputError);
}

}  // namespace
}  // namespace undulate
