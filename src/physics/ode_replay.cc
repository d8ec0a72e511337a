#include "physics/ode_replay.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "physics/ode_robot.h"

namespace formation {
namespace {

constexpr double kGravity = 9.81;  // [m/s²]
// A chassis tilted beyond this has flipped (as the physics backends declare it).
constexpr double kFlippedTilt = 60.0;  // [deg]

double Degrees(double radians) { return radians * 180.0 / M_PI; }

// One robot alone on a floor, destroyed with it.
class ReplayWorld {
 public:
  ReplayWorld(const RobotModel& model, const RecordedDrive& drive, double ground_friction)
      : ground_friction_(ground_friction) {
    world_ = dWorldCreate();
    dWorldSetGravity(world_, 0, 0, -kGravity);
    contacts_ = dJointGroupCreate(0);
    floor_ = dCreatePlane(nullptr, 0, 0, 1, 0);
    robot_ = std::make_unique<OdeRobot>(
        world_, nullptr, nullptr, model,
        OdeStartState(model, drive.x0, drive.y0, drive.theta0, drive.v0), &tag_, &tag_);
  }
  ~ReplayWorld() {
    robot_.reset();
    dGeomDestroy(floor_);
    dJointGroupDestroy(contacts_);
    dWorldDestroy(world_);
  }
  ReplayWorld(const ReplayWorld&) = delete;
  ReplayWorld& operator=(const ReplayWorld&) = delete;

  void Step(double left, double right, double h) {
    robot_->SetWheelTargets(left, right);
    robot_->TouchFloor(floor_, ground_friction_, contacts_);
    dWorldStep(world_, h);
    dJointGroupEmpty(contacts_);
  }
  BodyReading reading() const { return robot_->reading(); }

 private:
  double ground_friction_;
  OdeGeomTag tag_;
  dWorldID world_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  dGeomID floor_ = nullptr;
  std::unique_ptr<OdeRobot> robot_;
};

}  // namespace

OdeReplayEnd ReplayInOde(const RecordedDrive& drive, const RobotModel& model,
                         double ground_friction) {
  PrepareOdeThread();
  ReplayWorld robot(model, drive, ground_friction);
  OdeReplayEnd end;
  double x = drive.x0, y = drive.y0, yaw = 0;
  double heading = drive.theta0, yaw_before = std::remainder(drive.theta0, 2.0 * M_PI);
  for (const auto& [left, right] : drive.targets) {
    robot.Step(left, right, drive.h);
    const BodyReading pose = robot.reading();
    x = pose.x;
    y = pose.y;
    yaw = pose.yaw;
    end.max_tilt = std::max(end.max_tilt, Degrees(std::acos(std::clamp(pose.up_z, -1.0, 1.0))));
    if (!std::isfinite(x) || !std::isfinite(y) || end.max_tilt > kFlippedTilt) {
      end.fault = "the ODE replay went unstable or flipped the robot";
      break;
    }
    heading += std::remainder(yaw - yaw_before, 2.0 * M_PI);
    yaw_before = yaw;
  }
  end.x = x;
  end.y = y;
  end.theta = heading;
  return end;
}

ReplayGap BodyAgainstOde(const RecordedDrive& drive, const RobotModel& model,
                         double ground_friction) {
  const OdeReplayEnd end = ReplayInOde(drive, model, ground_friction);
  WheelReplay reference = ReplayOnKinematics(drive, model);  // for the distance and the turn
  reference.x = end.x;
  reference.y = end.y;
  reference.theta = end.theta;
  ReplayGap gap = GapTo(reference, drive.x, drive.y, drive.theta);
  gap.fault = end.fault;
  return gap;
}

}  // namespace formation
