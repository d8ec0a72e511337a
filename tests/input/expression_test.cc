#include "input/expression.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"

namespace formation {
namespace {

TEST(Expression, EvaluatesFunctionsOfTime) {
  const Expression path("-5*sin(t/5)", "x");
  EXPECT_DOUBLE_EQ(path.Evaluate(2.0), -5.0 * std::sin(0.4));
  EXPECT_FALSE(path.is_constant());
}

TEST(Expression, KnowsPiAndE) {
  const Expression constant("pi/4 + e", "x");
  EXPECT_TRUE(constant.is_constant());
  EXPECT_DOUBLE_EQ(constant.Evaluate(0.0), M_PI / 4 + M_E);
}

TEST(Expression, RejectsUnknownNamesWithContext) {
  try {
    Expression("sin(x)", "file.yaml:3:7: leader.path.x");
    FAIL();
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("file.yaml:3:7: leader.path.x = \"sin(x)\""), std::string::npos);
  }
}

TEST(Expression, DivisionByZeroGivesNonFiniteNotAnException) {
  const Expression pole("1/(t-1)", "x");
  EXPECT_FALSE(std::isfinite(pole.Evaluate(1.0)));
}

TEST(Expression, SurvivesBeingMoved) {
  Expression a("2*t", "x");
  Expression b = std::move(a);
  EXPECT_DOUBLE_EQ(b.Evaluate(3.0), 6.0);
}

}  // namespace
}  // namespace formation
