# expect: obstacle_unknown_shape.yaml:10:7:
# expect: world.obstacles[1]
# expect: "sphere": expected box or cylinder
name: bad
time: {duration: 2.0, dt: 0.01, log_every: 0.01}
controller: {k: 4.0}
world:
  obstacles:
    - cylinder: {center: [3, 3], radius: 0.5, height: 1}
    - sphere: {center: [5, 5], radius: 0.4}
leader:
  name: leader
  start: {x: 0.0, y: 0.0, v: 0.5, theta: 0.0}
  path: {x: "t", y: "0"}
followers:
  - name: f1
    distance: 1.0
    angle: 0.0
    start: {x: -1.0, y: 0.0, v: 0.5, theta: 0.0}
