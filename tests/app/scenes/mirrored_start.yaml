# A start of paper_square_limited (headings drawn by tools/random_starts.py, seed 1, draw 7)
# after which, under physics, the leader turns its braking into reversing and the square forms
# mirrored, while the ideal run drives forwards: the case comparison.json's differences must
# name (tests/app/cli_test.cc).
name: mirrored-start
time: {duration: 30.0, dt: 0.001, log_every: 0.01}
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
  start: {x: 4.0, y: 1.0, v: 0.5, theta: -0.3902637589682936}
  path: {x: "-5*sin(t/5)", y: "t/5"}
followers:
  - name: f1
    distance: 1.4142135624
    angle: 0.7853981634
    start: {x: 2.0, y: 0.0, v: 0.6, theta: -0.02631246341957061}
  - name: f2
    distance: 1.4142135624
    angle: -0.7853981634
    start: {x: 4.0, y: -3.0, v: 0.1, theta: -1.6770798603993817}
  - name: f3
    distance: 2.0
    angle: 0.0
    start: {x: 5.0, y: -2.0, v: 0.3, theta: -1.691015391860115}
