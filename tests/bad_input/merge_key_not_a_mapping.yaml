# expect: <<: a merge key takes a mapping or a list of mappings
name: bad
time: {duration: 2.0, dt: 0.01, log_every: 0.01}
leader:
  name: leader
  start: {x: 0.0, y: 0.0, v: 0.5, theta: 0.0}
  path: {x: "t", y: "0"}
followers:
  - {<<: 3, name: f, distance: 1.0, angle: 0.0, start: {x: -1.0, y: 0.0, v: 0.5, theta: 0.0}}
