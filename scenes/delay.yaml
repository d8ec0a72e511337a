# The paper's square (Section IV, limited commands) over a radio link: each robot broadcasts
# its state and command every 20 ms, they arrive 50 ms later, and 10 % are lost. The followers
# steer for where the robot they follow was up to ~0.15 s ago: the formation holds its shape,
# each follower ~5 cm behind its true slot (the leader's speed times the link's lag) where the
# ideal link gets within 1 mm.
name: delay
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
communication: {period: 0.02, delay: 0.05, loss: 0.1, seed: 1}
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
