#include "input/expression.h"

#include <muParser.h>

#include <cmath>

#include "common/error.h"

namespace formation {

// muParser keeps a pointer to the variable, so the parser and its variable live together on
// the heap and the Expression stays movable.
struct Expression::Impl {
  double t = 0.0;  // [s]
  mu::Parser parser;
};

namespace {

// Sets up `parser` for `text` and parses it now, so that a bad expression fails at load time
// rather than mid-run. Throws muParser's exception.
void Compile(const std::string& text, double* t, mu::Parser* parser) {
  parser->DefineConst("pi", M_PI);
  parser->DefineConst("e", M_E);
  parser->DefineVar("t", t);
  parser->SetExpr(text);
  parser->Eval();
}

std::string TooLong(const std::string& text) {
  return "is " + std::to_string(text.size()) + " characters long; an expression has at most " +
         std::to_string(kMaxExpressionLength);
}

}  // namespace

Expression::Expression(const std::string& text, const std::string& context)
    : impl_(std::make_unique<Impl>()), text_(text) {
  if (text.size() > kMaxExpressionLength) {
    throw InputError(context + " = " + Quoted(text) + ": " + TooLong(text));
  }
  try {
    Compile(text, &impl_->t, &impl_->parser);
    is_constant_ = impl_->parser.GetUsedVar().empty();
  } catch (const mu::Parser::exception_type& error) {
    throw InputError(context + " = " + Quoted(text) +
                     " is not a valid expression in t: " + error.GetMsg());
  }
}

Expression::~Expression() = default;
Expression::Expression(Expression&&) noexcept = default;
Expression& Expression::operator=(Expression&&) noexcept = default;

double Expression::Evaluate(double t) const {
  impl_->t = t;
  try {
    return impl_->parser.Eval();
  } catch (const mu::Parser::exception_type&) {
    // A runtime failure is reported like any other non-finite value: by the caller's check.
    return std::nan("");
  }
}

void CheckExpression(const std::string& text, const std::string& context) {
  Expression(text, context);
}

std::string ExpressionError(const std::string& text) {
  if (text.size() > kMaxExpressionLength) return TooLong(text);
  double t = 0.0;
  mu::Parser parser;
  try {
    Compile(text, &t, &parser);
  } catch (const mu::Parser::exception_type& error) {
    return error.GetMsg();
  }
  return "";
}

}  // namespace formation
