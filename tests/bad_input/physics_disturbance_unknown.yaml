# backend: bullet
# expect: physics_disturbance_unknown.yaml:6:24: physics.disturbance
# expect: "torque"
# expect: expected model, force or both
name: bad
physics: {disturbance: torque}
time: {duration: 2.0, dt: 0.01, log_every: 0.01}
leader: {name: leader, start: {x: 0, y: 0}, path: {x: "t", y: "0"}}
followers:
  - {name: f1, distance: 1.0, angle: 0.0, start: {x: -1.5, y: 0}}
