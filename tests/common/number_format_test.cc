#include "common/number_format.h"

#include <gtest/gtest.h>

namespace formation {
namespace {

TEST(NumberFormat, NumbersRoundTripAndTimesReadWell) {
  const double t = 0.1 + 0.2;  // 0.30000000000000004
  EXPECT_EQ(FormatNumber(t), "0.30000000000000004");
  EXPECT_EQ(FormatTime(t), "0.3");
  double sum = 0.0;
  for (int k = 0; k < 16144; ++k) sum += 0.001;  // a time reached by adding dt
  EXPECT_NE(FormatNumber(sum), "16.144");
  EXPECT_EQ(FormatTime(sum), "16.144");
  EXPECT_EQ(FormatTime(1234.56789), "1234.56789");
  EXPECT_EQ(FormatTime(60), "60");
}

}  // namespace
}  // namespace formation
