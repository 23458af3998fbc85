// core/util/format.h: the two decimal forms of a double, and that both read back exactly.
#include "core/util/format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace remesh {
namespace {

TEST(Format, ShortestDecimal) {
  EXPECT_EQ(shortest_decimal(1.0), "1");
  EXPECT_EQ(shortest_decimal(0.3), "0.3");
  EXPECT_EQ(shortest_decimal(-2.5), "-2.5");
  EXPECT_EQ(shortest_decimal(1e-9), "1e-09");
  EXPECT_EQ(shortest_decimal(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(shortest_decimal(std::nan("")), "nan");
}

TEST(Format, SeventeenDigits) {
  EXPECT_EQ(decimal_17g(1.0), "1");
  EXPECT_EQ(decimal_17g(0.3), "0.29999999999999999");
  EXPECT_EQ(decimal_17g(-std::numeric_limits<double>::denorm_min()), "-4.9406564584124654e-324");
  EXPECT_EQ(decimal_17g(std::numeric_limits<double>::infinity()), "inf");
}

TEST(Format, BothReadBack) {
  for (double x : {0.1, 1.0 / 3.0, 6.02214076e23, -1e-300, 123456789.125}) {
    EXPECT_EQ(std::stod(shortest_decimal(x)), x);
    EXPECT_EQ(std::stod(decimal_17g(x)), x);
  }
}

}  // namespace
}  // namespace remesh
