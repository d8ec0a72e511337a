# expect: recursive_alias.yaml:6:40: not valid YAML: *start refers to a mapping or list it is inside of (a recursive alias)
name: bad
time: {duration: 2.0, dt: 0.01, log_every: 0.01}
leader: {name: l, start: {x: 0, y: 0}, path: {x: t, y: '0'}}
followers:
  - {name: f, start: &start {x: -1, y: *start}, distance: 1, angle: 0}
