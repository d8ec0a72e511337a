# The paper's Section IV square (scenes/paper_square_limited.yaml) on TurtleBot3 Burgers, scaled
# to what a Burger can do: 0.22 m/s and 2.75 rad/s in place at the wheels (ROBOTIS: 0.22 m/s,
# 2.84 rad/s). The path is the paper's S, 0.3 times as wide and three times as slow (at most
# 0.11 m/s, half the top speed, so that the outer follower can keep up through the bends); the
# square's edges are 0.35 times the paper's (0.5 m, 0.7 m behind); the disturbance sin(t) is
# scaled with the speeds. The command limits are the robot's; the lags are what `formation
# identify models/turtlebot3_burger/turtlebot3_burger.urdf` finds the robot follows.
name: turtlebot3-square
time: {duration: 120.0, dt: 0.001, log_every: 0.01}
model: ../models/turtlebot3_burger/turtlebot3_burger.urdf
robot: {lambda_v: 5.0, lambda_theta: 3.0}   # identify: a 1 rad heading step departs 6.7 % at 5/s
controller:
  lambda: 2.0
  k: 1.0
  switch: tanh
  switch_slope: 5.0
  v_min: 0.02
  v_max: 0.22
  omega_max: 2.5
  low_speed: hysteresis
  direction: forward   # a TurtleBot that starts at rest reverses for good otherwise
disturbance: {v: "0.05*sin(t)", theta: "0.3*sin(t)"}
leader:
  name: leader
  start: {x: 0.0, y: 0.0, v: 0.0, theta: 3.1415926536}
  path: {x: "-1.5*sin(t/15)", y: "t/40"}
followers:
  - name: f1
    distance: 0.4949747468
    angle: 0.7853981634
    start: {x: 0.45, y: 0.25, v: 0.0, theta: 2.8}
  - name: f2
    distance: 0.4949747468
    angle: -0.7853981634
    start: {x: 0.25, y: -0.45, v: 0.0, theta: -2.9}
  - name: f3
    distance: 0.7
    angle: 0.0
    start: {x: 0.8, y: 0.1, v: 0.0, theta: 3.0}
