# Obstacles: a line abreast of three robots drives east at 0.5 m/s, with the rear follower
# behind the leader. A wall stands across the right-hand follower's lane at x = 6 m, and a
# pillar between the leader's lane and the left-hand follower's at x = 10 m, with 0.4 m to
# spare on either side. Under bullet f1 drives into the wall and stays pressed against it (its
# slot is straight ahead, beyond the wall; the law knows nothing of obstacles); the others
# pass the pillar untouched. The ideal model has no bodies: f1 drives through the wall and
# the run reports how long its footprint overlapped it.
name: obstacles
time: {duration: 30.0, dt: 0.001, log_every: 0.01}
robot: {lambda_v: 10.0, lambda_theta: 10.0}
controller:
  lambda: 2.0
  k: 1.0
  switch: tanh
  switch_slope: 5.0
  v_min: 0.05
  v_max: 1.5
  omega_max: 4.0
  low_speed: hysteresis
  direction: forward
world:
  obstacles:
    - box: {center: [6.0, -1.5], size: [0.2, 1.6, 0.4], yaw: 0.0}
    - cylinder: {center: [10.0, 0.75], radius: 0.35, height: 0.6}
leader:
  name: leader
  start: {x: 0.0, y: 0.0, v: 0.5, theta: 0.0}
  path: {x: "0.5*t", y: "0"}
followers:
  - name: f1
    distance: 1.5
    angle: pi/2
    start: {x: 0.0, y: -1.5, v: 0.5, theta: 0.0}
  - name: f2
    distance: 1.5
    angle: -pi/2
    start: {x: 0.0, y: 1.5, v: 0.5, theta: 0.0}
  - name: f3
    distance: 1.5
    angle: 0.0
    start: {x: -1.5, y: 0.0, v: 0.5, theta: 0.0}
