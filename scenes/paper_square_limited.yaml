# Section IV of the paper, with NOTES.md errata 3-5 applied: a leader on the path
# x = -5 sin(t/5), y = t/5 and three followers in a square of edge sqrt(2), every robot
# disturbed by sin(t) in both its speed and heading dynamics. This is the realistic variant: the
# law with the robot-level limits a real robot has: |Vc| <= 3 m/s, commanded yaw rate <= 20 rad/s.
name: paper-square-limited
time: {duration: 60.0, dt: 0.001, log_every: 0.01}
robot: {lambda_v: 10.0, lambda_theta: 10.0}
controller:
  lambda: 5.0
  k: 4.0
  switch: tanh
  switch_slope: 5.0
  v_min: 0.05
  v_max: 3.0
  omega_max: 20.0
disturbance: {v: "sin(t)", theta: "sin(t)"}
leader:
  name: leader
  start: {x: 4.0, y: 1.0, v: 0.5, theta: 0.7853981634}
  path: {x: "-5*sin(t/5)", y: "t/5"}
followers:
  - name: f1
    distance: 1.4142135624
    angle: 0.7853981634
    start: {x: 2.0, y: 0.0, v: 0.6, theta: 0.1}
  - name: f2
    distance: 1.4142135624
    angle: -0.7853981634
    start: {x: 4.0, y: -3.0, v: 0.1, theta: -0.2}
  - name: f3
    distance: 2.0
    angle: 0.0
    start: {x: 5.0, y: -2.0, v: 0.3, theta: -0.3}
