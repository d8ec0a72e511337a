# A column of five robots where each follows the one ahead of it (`follows`), not the
# leader: errors and heading rates propagate down the chain. Each follower keeps 1 m behind
# and 0.3 rad to the side of its predecessor, so the column fans out into a curved line.
name: chain
time: {duration: 60.0, dt: 0.001, log_every: 0.01}
robot: {lambda_v: 10.0, lambda_theta: 10.0}
controller: {lambda: 4.0, k: 3.0, switch: tanh, switch_slope: 5.0, v_min: 0.05,
             v_max: 3.0, omega_max: 20.0}
disturbance: {v: "0.5*sin(t)", theta: "0.5*sin(t)"}
leader:
  name: head
  start: {x: 0.0, y: 0.0, v: 0.5, theta: 0.0}
  path: {x: "0.6*t", y: "2*sin(t/8)"}
followers:
  - {name: c1, follows: head, distance: 1.0, angle: 0.3, start: {x: -1.2, y: -0.2, v: 0.3, theta: 0.0}}
  - {name: c2, follows: c1,   distance: 1.0, angle: 0.3, start: {x: -2.3, y: -0.8, v: 0.2, theta: 0.1}}
  - {name: c3, follows: c2,   distance: 1.0, angle: 0.3, start: {x: -3.1, y: -1.3, v: 0.0, theta: 0.2}}
  - {name: c4, follows: c3,   distance: 1.0, angle: 0.3, start: {x: -3.9, y: -2.1, v: 0.0, theta: 0.4}}
