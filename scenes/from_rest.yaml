# Every robot starts at rest, as a real formation does when it is switched on: a leader and
# six followers in two ranks (a chevron of three behind the leader, a line of three behind
# that), parked roughly where their slots will be but facing in different directions. The
# leader's path eases in from standing (its speed ramps up over the first 4 s) and then bends
# left. Command limits on; low_speed: hysteresis keeps each robot's direction while |V| < ε,
# which a body at rest under physics needs (its measured V is ±1e-4 m/s, and under
# low_speed: paper the heading command would flip with it every step), and ε = v_min = 0.5 m/s
# keeps the law's heading gain at low speed, 1/(λθ ε), within what a body with inertia and
# traction can follow (docs/controller.md). Both backends end in the same formation.
name: from-rest
time: {duration: 30.0, dt: 0.001, log_every: 0.01}
robot: {lambda_v: 10.0, lambda_theta: 10.0}
controller: {lambda: 3.0, k: 2.5, switch: tanh, switch_slope: 5.0, v_min: 0.5,
             v_max: 2.0, omega_max: 10.0, low_speed: hysteresis}
disturbance: {v: "0.2*sin(t)", theta: "0.2*sin(0.7*t)"}
leader:
  name: lead
  start: {x: 0.0, y: 0.0, v: 0.0, theta: 0.0}
  # 0.8 m/s after a smooth start (x = 0.8 (t − 4 (1 − e^(−t/4)))), then a left bend from 12 s.
  path: {x: "t < 12 ? 0.8*(t - 4*(1 - exp(-t/4))) : 0.8*(12 - 4*(1 - exp(-3))) + 0.8*(1 - exp(-3))*10*sin((t-12)/10)",
         y: "t < 12 ? 0 : 0.8*(1 - exp(-3))*10*(1 - cos((t-12)/10))"}
followers:
  - {name: a1, distance: 1.5, angle: 0.785398, start: {x: -1.1, y: -1.0, v: 0.0, theta: 0.5}}
  - {name: a2, distance: 1.5, angle: -0.785398, start: {x: -1.0, y: 1.1, v: 0.0, theta: 0.4}}
  - {name: a3, distance: 1.5, angle: 0.0, start: {x: -1.6, y: 0.0, v: 0.0, theta: 1.2}}
  - {name: b1, follows: a1, distance: 1.2, angle: 0.0, start: {x: -2.3, y: -1.1, v: 0.0, theta: -1.0}}
  - {name: b2, follows: a3, distance: 1.2, angle: 0.0, start: {x: -2.9, y: 0.1, v: 0.0, theta: 2.5}}
  - {name: b3, follows: a2, distance: 1.2, angle: 0.0, start: {x: -2.5, y: 1.0, v: 0.0, theta: 0.3}}
