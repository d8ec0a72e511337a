# expect: obstacle_on_start.yaml:17: followers[0].start (f1)
# expect: obstacle_on_start.yaml:11:7: world.obstacles[1]
# expect: inside it
# expect: every robot starts clear of the obstacles
name: bad
time: {duration: 2.0, dt: 0.01, log_every: 0.01}
controller: {k: 4.0}
world:
  obstacles:
    - cylinder: {center: [3, 3], radius: 0.5, height: 1}
    - box: {center: [-1.1, 0.1], size: [0.4, 0.4, 0.3]}
leader:
  name: leader
  start: {x: 0.0, y: 0.0, v: 0.5, theta: 0.0}
  path: {x: "t", y: "0"}
followers:
  - name: f1
    distance: 1.0
    angle: 0.0
    start: {x: -1.0, y: 0.0, v: 0.5, theta: 0.0}
