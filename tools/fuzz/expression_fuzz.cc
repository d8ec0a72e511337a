// libFuzzer target: path/disturbance expressions, compiled and evaluated over a few instants.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/error.h"
#include "input/expression.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const formation::Expression expression(text, "fuzz");
    for (const double t : {0.0, 0.5, 1.0, -3.0, 1e6}) expression.Evaluate(t);
  } catch (const formation::InputError&) {
  }
  return 0;
}
