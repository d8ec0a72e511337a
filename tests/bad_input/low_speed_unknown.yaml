# expect: leader.controller.low_speed
# expect: "hysterisis"
# expect: expected paper or hysteresis
name: bad
time: {duration: 2.0, dt: 0.01, log_every: 0.01}
leader: {name: l, start: {x: 0, y: 0}, path: {x: "t", y: "0"}, controller: {low_speed: hysterisis}}
followers:
  - {name: f, distance: 1, angle: 0, start: {x: -1, y: 0}}
