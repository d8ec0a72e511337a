#pragma once
// What the model tests share.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/error.h"
#include "model/robot_model.h"

namespace formation::testing {

/// LoadRobotModel(path) throws InputError, and its message holds every fragment.
inline void ExpectLoadError(const std::string& path, const std::vector<std::string>& fragments) {
  try {
    LoadRobotModel(path);
    FAIL() << "no error for " << path;
  } catch (const InputError& error) {
    for (const std::string& fragment : fragments) {
      EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos)
          << error.what() << "\n  lacks: " << fragment;
    }
  }
}

}  // namespace formation::testing
