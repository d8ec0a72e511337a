# backend: bullet
# expect: model_key_negative_gain.yaml:9:27: model.tracker.heading_gain: = -2
# expect: model.tracker.heading_gain
# expect: >= 0
name: bad
time: {duration: 2.0, dt: 0.01, log_every: 0.01}
model:
  file: ../../models/turtlebot3_burger/turtlebot3_burger.urdf
  tracker: {heading_gain: -2}
leader: {name: leader, start: {x: 0, y: 0}, path: {x: "0.1*t", y: "0"}}
followers:
  - {name: f1, distance: 0.5, angle: 0.0, start: {x: -0.5, y: 0}}
