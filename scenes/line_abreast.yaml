# Five robots side by side (line abreast), 1 m apart, sweeping along a gentle S-curve. The
# followers' slots are at ±90° in the leader's frame, so the outer robots must speed up and
# slow down through every bend. Mild disturbances, command limits of a real robot.
name: line-abreast
time: {duration: 40.0, dt: 0.001, log_every: 0.01}
robot: {lambda_v: 10.0, lambda_theta: 10.0}
controller: {lambda: 3.0, k: 2.0, switch: tanh, switch_slope: 5.0, v_min: 0.05,
             v_max: 2.5, omega_max: 15.0}
disturbance: {v: "0.3*sin(t)", theta: "0.3*cos(1.3*t)"}
leader:
  name: leader
  start: {x: 0.0, y: 0.0, v: 0.8, theta: 0.3}
  path: {x: "0.8*t", y: "1.5*sin(t/6)"}
followers:
  - {name: right1, distance: 1.0, angle: pi/2,  start: {x: 0.0, y: -1.2, v: 0.5, theta: 0.0}}
  - {name: left1,  distance: 1.0, angle: -pi/2, start: {x: -0.4, y: 1.1, v: 0.5, theta: 0.2}}
  - {name: right2, distance: 2.0, angle: pi/2,  start: {x: -0.5, y: -2.3, v: 0.0, theta: 0.0}}
  - {name: left2,  distance: 2.0, angle: -pi/2, start: {x: -0.6, y: 1.8, v: 0.3, theta: 0.2}}
