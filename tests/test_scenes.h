#pragma once
// Small scenes shared by several tests, inline like MuJoCo's inline XML.

#include <string>

namespace formation::testing {

/// Section IV with errata applied (the shipped paper scene, minus its comments).
inline const std::string kPaperSquareYaml = R"yaml(
name: paper-square
time: {duration: 60.0, dt: 0.001, log_every: 0.01}
robot: {lambda_v: 10.0, lambda_theta: 10.0}
controller: {lambda: 5.0, k: 4.0, switch: tanh, switch_slope: 5.0, v_min: 0.05}
disturbance: {v: "sin(t)", theta: "sin(t)"}
leader:
  name: leader
  start: {x: 4.0, y: 1.0, v: 0.5, theta: 0.7853981634}
  path: {x: "-5*sin(t/5)", y: "t/5"}
followers:
  - {name: f1, distance: 1.4142135624, angle: 0.7853981634,
     start: {x: 2.0, y: 0.0, v: 0.6, theta: 0.1}}
  - {name: f2, distance: 1.4142135624, angle: -0.7853981634,
     start: {x: 4.0, y: -3.0, v: 0.1, theta: -0.2}}
  - {name: f3, distance: 2.0, angle: 0.0,
     start: {x: 5.0, y: -2.0, v: 0.3, theta: -0.3}}
)yaml";

/// A leader on a straight line at 1 m/s and one follower already in its slot: e = ė = 0.
inline const std::string kStraightLineYaml = R"yaml(
name: straight
time: {duration: 5.0, dt: 0.001, log_every: 0.01}
leader:
  name: leader
  start: {x: 0.0, y: 0.0, v: 1.0, theta: 0.0}
  path: {x: "t", y: "0"}
followers:
  - {name: f1, distance: 1.0, angle: 0.0, start: {x: -1.0, y: 0.0, v: 1.0, theta: 0.0}}
)yaml";

/// A leader on a straight line and one follower in its slot, 20 s, with `extra` (scene-wide
/// keys such as "communication: {delay: 0.1}") added at the top level.
inline std::string TwoRobotsYaml(const std::string& extra) {
  return "name: two\ntime: {duration: 20, dt: 0.001, log_every: 0.01}\n" + extra +
         "\nleader: {name: a, start: {x: 0, y: 0, v: 1, theta: 0}, path: {x: \"t\", y: \"0\"}}\n"
         "followers:\n  - {name: b, distance: 1, angle: 0, start: {x: -1, y: 0, v: 1, theta: 0}}\n";
}

}  // namespace formation::testing
