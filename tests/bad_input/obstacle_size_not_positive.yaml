# expect: obstacle_size_not_positive.yaml:9:46:
# expect: world.obstacles[0].box.size[2]
# expect: = 0. Violated constraint: in (0, 1e7] m
name: bad
time: {duration: 2.0, dt: 0.01, log_every: 0.01}
controller: {k: 4.0}
world:
  obstacles:
    - box: {center: [5, 5], size: [0.4, 0.4, 0]}
leader:
  name: leader
  start: {x: 0.0, y: 0.0, v: 0.5, theta: 0.0}
  path: {x: "t", y: "0"}
followers:
  - name: f1
    distance: 1.0
    angle: 0.0
    start: {x: -1.0, y: 0.0, v: 0.5, theta: 0.0}
