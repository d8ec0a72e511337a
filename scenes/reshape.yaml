# A formation that changes shape: the limited paper square (scenes/paper_square_limited.yaml)
# opens into a wedge between t = 15 s and t = 35 s. Both arms swing out from 45° to 60° behind
# the leader, and the rear follower moves from straight behind it to the end of the right arm,
# twice as far out as f1: d and angle are expressions in t, eased by tanh so that the slots
# move without a jump (q̇ and q̈ enter the followers' targets). direction: forward keeps every
# robot driving forwards, so that physics ends in the same wedge as the ideal model (the
# limited paper square's leader reverses under bullet otherwise; docs/controller.md).
name: reshape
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
  direction: forward
disturbance: {v: "sin(t)", theta: "sin(t)"}
leader:
  name: leader
  start: {x: 4.0, y: 1.0, v: 0.5, theta: 0.7853981634}
  path: {x: "-5*sin(t/5)", y: "t/5"}
followers:
  - name: f1
    distance: 1.4142135624
    angle: "pi/4 + pi/12*0.5*(1 + tanh(0.5*(t - 25)))"
    start: {x: 2.0, y: 0.0, v: 0.6, theta: 0.1}
  - name: f2
    distance: 1.4142135624
    angle: "-pi/4 - pi/12*0.5*(1 + tanh(0.5*(t - 25)))"
    start: {x: 4.0, y: -3.0, v: 0.1, theta: -0.2}
  - name: f3
    distance: "2 + 0.8284271247*0.5*(1 + tanh(0.5*(t - 25)))"
    angle: "pi/3*0.5*(1 + tanh(0.5*(t - 25)))"
    start: {x: 5.0, y: -2.0, v: 0.3, theta: -0.3}
