# A wedge of six followers behind the leader (a flying-V: three ranks, 1.2 m between ranks),
# following a road-like path: straight, a left bend, straight. Per-robot overrides: the
# outermost pair are heavier robots (slower speed lag) with a stronger switching gain.
name: wedge-6
time: {duration: 50.0, dt: 0.001, log_every: 0.01}
robot: {lambda_v: 10.0, lambda_theta: 10.0}
controller: {lambda: 3.0, k: 2.5, switch: tanh, switch_slope: 5.0, v_min: 0.05,
             v_max: 3.0, omega_max: 20.0}
disturbance: {v: "0.5*sin(t)", theta: "0.5*sin(0.7*t)"}
leader:
  name: apex
  start: {x: 0.0, y: 0.0, v: 1.0, theta: 0.0}
  path: {x: "t < 15 ? t : 15 + 8*sin((t-15)/8)", y: "t < 15 ? 0 : 8 - 8*cos((t-15)/8)"}
followers:
  - {name: r1, distance: 1.5620499352, angle: 0.6947382762, start: {x: -1.0, y: -1.0, v: 0.5, theta: 0.0}}
  - {name: l1, distance: 1.5620499352, angle: -0.6947382762, start: {x: -1.4, y: 0.8, v: 0.5, theta: 0.0}}
  - {name: r2, distance: 3.1240998703, angle: 0.6947382762, start: {x: -2.6, y: -2.2, v: 0.0, theta: 0.3}}
  - {name: l2, distance: 3.1240998703, angle: -0.6947382762, start: {x: -2.2, y: 1.7, v: 0.0, theta: -0.2}}
  - name: r3
    distance: 4.6861498055
    angle: 0.6947382762
    start: {x: -3.4, y: -3.0, v: 0.0, theta: 0.0}
    robot: {lambda_v: 4.0}
    controller: {k: 4.0}
  - name: l3
    distance: 4.6861498055
    angle: -0.6947382762
    start: {x: -3.8, y: 2.8, v: 0.0, theta: 0.0}
    robot: {lambda_v: 4.0}
    controller: {k: 4.0}
