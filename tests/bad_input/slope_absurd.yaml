# expect: followers[0].controller.switch_slope
# expect: switch_slope in (0, 1e6] s/m
name: bad
time: {duration: 2.0, dt: 0.01, log_every: 0.01}
leader: {name: l, start: {x: 0, y: 0}, path: {x: "t", y: "0"}}
followers:
  - {name: f, distance: 1, angle: 0, start: {x: -1, y: 0}, controller: {switch_slope: 5e9}}
