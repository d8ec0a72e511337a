#include "sim/trajectory_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "scene/scene_loader.h"
#include "sim/trajectory_reader.h"
#include "test_scenes.h"

namespace formation {
namespace {

TEST(TrajectoryCsv, WritesHeaderAndOneRowPerRobotWithMeasuredSlot) {
  const Scene scene = ParseScene(testing::kStraightLineYaml, "straight.yaml");
  const std::string path = ::testing::TempDir() + "rows.csv";
  RobotStates states;
  states.x = {0.0, -1.0};
  states.y = {0.0, 0.5};
  states.v = {1.0, 0.1};
  states.theta = {M_PI / 2, 0.0};
  ControlOutput control;
  control.Resize(2);
  control.x_ref = {0.25, -1.0};
  {
    TrajectoryCsvWriter writer(scene, path);
    ASSERT_TRUE(writer.Record(0.1, states, control));
    ASSERT_TRUE(writer.Close());
  }
  std::ifstream file(path);
  std::string header, leader, follower;
  std::getline(file, header);
  std::getline(file, leader);
  std::getline(file, follower);
  EXPECT_EQ(header, "t,robot,x,y,v,theta,v_cmd,theta_cmd,x_ref,y_ref,e_x,e_y,distance,angle");
  EXPECT_EQ(leader, "0.1,leader,0,0,1,1.5707963267948966,0,0,0.25,0,-0.25,0,,");
  // Leader at the origin facing +y; follower at (−1, 0.5): in the leader's frame the leader
  // is at r = R(θ)ᵀ (p_ℓ − p) = (−0.5, −1).
  std::stringstream row(follower);
  std::vector<std::string> cells;
  for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
  ASSERT_EQ(cells.size(), 14u);
  EXPECT_DOUBLE_EQ(std::stod(cells[12]), std::hypot(0.5, 1.0));
  EXPECT_DOUBLE_EQ(std::stod(cells[13]), std::atan2(-1.0, -0.5));
}

TEST(TrajectoryCsv, NumbersRoundTripExactly) {
  const Scene scene = ParseScene(testing::kStraightLineYaml, "straight.yaml");
  const std::string path = ::testing::TempDir() + "exact.csv";
  RobotStates states;
  states.x = {0.1 + 0.2, 1.0 / 3.0};
  states.y = {-1e-300, 12345.678901234567};
  states.v = {0.0, 0.0};
  states.theta = {0.0, 0.0};
  ControlOutput control;
  control.Resize(2);
  {
    TrajectoryCsvWriter writer(scene, path);
    ASSERT_TRUE(writer.Record(0.0, states, control));
  }
  std::ifstream file(path);
  std::string line;
  std::getline(file, line);
  for (int i = 0; i < 2; ++i) {
    std::getline(file, line);
    std::stringstream row(line);
    std::vector<std::string> cells;
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    EXPECT_EQ(std::stod(cells[2]), states.x[i]);
    EXPECT_EQ(std::stod(cells[3]), states.y[i]);
  }
}

TEST(TrajectoryCsv, FullDiskIsReportedNotIgnored) {
  const Scene scene = ParseScene(testing::kStraightLineYaml, "straight.yaml");
  TrajectoryCsvWriter writer(scene, "/dev/full");
  EXPECT_FALSE(writer.Close());
  EXPECT_NE(writer.error().find("/dev/full"), std::string::npos);
}

// A run directory edited or damaged by hand is refused with the line, not drawn wrongly.
TEST(TrajectoryCsvReader, RefusesNonFiniteValuesAndTimeGoingBack) {
  const Scene scene = ParseScene(testing::kStraightLineYaml, "straight.yaml");
  const std::string header =
      "t,robot,x,y,v,theta,v_cmd,theta_cmd,x_ref,y_ref,e_x,e_y,distance,angle\n";
  const auto sample = [](const std::string& t, const std::string& x) {
    return t + ",leader," + x + ",0,1,0,0,0,0,0,0,0,,\n" + t + ",f1,-1,0,1,0,0,0,0,0,0,0,1,0\n";
  };
  const auto read = [&](const std::string& text) {
    const std::string path = ::testing::TempDir() + "read.csv";
    std::ofstream(path) << text;
    try {
      ReadTrajectoryCsv(path, scene);
      return std::string("read");
    } catch (const InputError& error) {
      return std::string(error.what());
    }
  };
  EXPECT_EQ(read(header + sample("0", "0") + sample("0.1", "0.1")), "read");
  EXPECT_NE(read(header + sample("0", "0") + sample("0.1", "nan"))
                .find("read.csv:4: column 3 (nan) is not a finite number"),
            std::string::npos);
  EXPECT_NE(read(header + sample("0.1", "0") + sample("0", "0"))
                .find("read.csv:4: t = 0 does not follow the previous sample's t"),
            std::string::npos);
  EXPECT_NE(read(header + sample("0", "0") + sample("0", "0")).find("does not follow"),
            std::string::npos);
}

}  // namespace
}  // namespace formation
