# The paper's square formation (paper_square_limited.yaml: the same path, starts, limits and
# sin(t) disturbances) run by the classic baseline, Kanayama et al.'s tracking law, on every
# robot. Each law's gains are under its name, so that any law may be chosen:
#   formation run scenes/baseline_square.yaml --set controller.law=sliding_mode
# is the paper's run again, and `--set followers[1].controller.law=sliding_mode` mixes them.
name: baseline-square
time: {duration: 60.0, dt: 0.001, log_every: 0.01}
robot: {lambda_v: 10.0, lambda_theta: 10.0}
controller:
  law: kanayama
  kanayama: {k_x: 2.0, k_y: 4.0, k_theta: 4.0}
  sliding_mode: {lambda: 5.0, k: 4.0, switch: tanh, switch_slope: 5.0}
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
