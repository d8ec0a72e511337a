# A mixed formation: a Pioneer 3-DX leads a TurtleBot3 Waffle Pi and two Burgers in a wedge on a
# gentle S. Each robot is its own model (models/), with its own command limits: the Pioneer's
# 1.2 m/s, the Waffle Pi's 0.26 m/s, the Burgers' 0.22 m/s. The path asks 0.1 m/s at most, so
# that the TurtleBots on the outside of a bend can keep up. Each robot's lags are ones
# `formation identify` finds its model follows under Bullet and ODE (validate warns otherwise).
# Frames draw each robot as itself.
name: mixed-pioneer-turtlebots
time: {duration: 90.0, dt: 0.001, log_every: 0.01}
model: ../models/turtlebot3_burger/turtlebot3_burger.urdf
robot: {lambda_v: 5.0, lambda_theta: 3.0}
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
disturbance: {v: "0.02*sin(t)", theta: "0.1*sin(t)"}
leader:
  name: pioneer
  model: ../models/pioneer3dx/pioneer3dx.urdf
  controller: {v_max: 1.2, omega_max: 5.0}
  start: {x: 0.0, y: 0.0, v: 0.0, theta: 0.0}
  path: {x: "0.08*t", y: "0.6*sin(t/15)"}
followers:
  - name: waffle
    model: ../models/turtlebot3_waffle_pi/turtlebot3_waffle_pi.urdf
    controller: {v_max: 0.26, omega_max: 1.8}
    robot: {lambda_theta: 2.0}   # `formation identify`: a 1 rad heading step departs 5.2 % at 3/s
    distance: 1.0
    angle: 0.0
    start: {x: -1.1, y: 0.1, v: 0.0, theta: 0.0}
  - name: burger_left
    distance: 0.9
    angle: -0.6
    start: {x: -0.7, y: 0.6, v: 0.0, theta: 0.2}
  - name: burger_right
    distance: 0.9
    angle: 0.6
    start: {x: -0.8, y: -0.5, v: 0.0, theta: -0.2}
