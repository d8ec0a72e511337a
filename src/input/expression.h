#pragma once
// A scalar function of time written by the user, e.g. "-5*sin(t/5)". Parsed by muParser:
// the usual operators and functions, the variable t [s] and the constants pi and e.

#include <cstddef>
#include <memory>
#include <string>

namespace formation {

/// The longest expression text read: a piecewise path of a few hundred pieces fits, and
/// muParser never compiles a document-sized one.
constexpr size_t kMaxExpressionLength = 10000;

/// A compiled expression in the single variable t.
class Expression {
 public:
  /// Compiles `text`. Throws InputError whose message starts with `context` (file, line and
  /// key path) when the text does not parse or uses a name other than t, pi, e.
  Expression(const std::string& text, const std::string& context);
  ~Expression();
  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;

  /// Value at time t [s]. May be non-finite (e.g. 1/(t-1) at t = 1); callers check.
  double Evaluate(double t) const;

  /// True when the text does not mention t, so one evaluation serves the whole run.
  bool is_constant() const { return is_constant_; }
  const std::string& text() const { return text_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string text_;
  bool is_constant_ = false;
};

/// Checks `text` as Expression would, throwing the same InputError, without keeping it.
void CheckExpression(const std::string& text, const std::string& context);

/// "" when `text` compiles, else why not (muParser's message), for callers that accept a
/// number or an expression and word the error themselves.
std::string ExpressionError(const std::string& text);

}  // namespace formation
