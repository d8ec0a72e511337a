# The leader drives a circle of radius 4 m at 1 m/s (a constant turn rate of 0.25 rad/s), with
# three followers in a triangle behind it: the inner follower drives a tighter, slower circle
# than the outer one. Paper-sized disturbances (sin t) and gains, with command limits.
name: circle
time: {duration: 60.0, dt: 0.001, log_every: 0.01}
robot: {lambda_v: 10.0, lambda_theta: 10.0}
controller: {lambda: 5.0, k: 4.0, switch: tanh, switch_slope: 5.0, v_min: 0.05,
             v_max: 3.0, omega_max: 20.0}
disturbance: {v: "sin(t)", theta: "sin(t)"}
leader:
  name: leader
  start: {x: 4.0, y: 0.0, v: 1.0, theta: pi/2}
  path: {x: "4*cos(t/4)", y: "4*sin(t/4)"}
followers:
  - {name: inner, distance: 1.4142135624, angle: -pi/4, start: {x: 2.5, y: -1.5, v: 0.5, theta: 1.2}}
  - {name: outer, distance: 1.4142135624, angle: pi/4,  start: {x: 5.5, y: -1.0, v: 0.5, theta: 1.6}}
  - {name: tail,  distance: 2.0, angle: 0.0, start: {x: 4.5, y: -2.5, v: 0.0, theta: 1.5}}
