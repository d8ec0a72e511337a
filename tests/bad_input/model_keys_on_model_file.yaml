# backend: bullet
# expect: model_keys_on_model_file.yaml:7:
# expect: diffbot.yaml: tracker, wheels and casters under a scene's model: are for URDF robots
name: bad
time: {duration: 2.0, dt: 0.01, log_every: 0.01}
model:
  file: ../../models/diffbot.yaml
  tracker: {heading_gain: 10}
leader: {name: leader, start: {x: 0, y: 0}, path: {x: "t", y: "0"}}
followers:
  - {name: f1, distance: 1.0, angle: 0.0, start: {x: -1, y: 0}}
