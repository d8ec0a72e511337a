# A chain of 8 followers of followers under the paper's law, with a disturbance and
# v_max = 3: the run completes, but the chain breaks at depth 7 (r7 and r8 end metres
# from their slots). The result line must say so beside "ok" (tests/app/cli_test.cc).
name: chain8
time: {duration: 60.0, dt: 0.001, log_every: 0.01}
robot: {lambda_v: 10.0, lambda_theta: 10.0}
controller: {lambda: 4.0, k: 3.0, switch: tanh, switch_slope: 5.0, v_min: 0.05,
             v_max: 3.0, omega_max: 20.0}
disturbance: {v: "0.5*sin(t)", theta: "0.5*sin(t)"}
leader:
  name: r0
  start: {x: 0.0, y: 0.0, v: 0.5, theta: 0.0}
  path: {x: "0.6*t", y: "2*sin(t/8)"}
followers:
  - {name: r1, follows: r0, distance: 1.0, angle: 0.3, start: {x: -1.1, y: -0.4, v: 0.0, theta: 0.0}}
  - {name: r2, follows: r1, distance: 1.0, angle: 0.3, start: {x: -2.2, y: -0.8, v: 0.0, theta: 0.0}}
  - {name: r3, follows: r2, distance: 1.0, angle: 0.3, start: {x: -3.3, y: -1.2, v: 0.0, theta: 0.0}}
  - {name: r4, follows: r3, distance: 1.0, angle: 0.3, start: {x: -4.4, y: -1.6, v: 0.0, theta: 0.0}}
  - {name: r5, follows: r4, distance: 1.0, angle: 0.3, start: {x: -5.5, y: -2.0, v: 0.0, theta: 0.0}}
  - {name: r6, follows: r5, distance: 1.0, angle: 0.3, start: {x: -6.6, y: -2.4, v: 0.0, theta: 0.0}}
  - {name: r7, follows: r6, distance: 1.0, angle: 0.3, start: {x: -7.7, y: -2.8, v: 0.0, theta: 0.0}}
  - {name: r8, follows: r7, distance: 1.0, angle: 0.3, start: {x: -8.8, y: -3.2, v: 0.0, theta: 0.0}}
