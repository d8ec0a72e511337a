# expect: controller.k
# expect: = 1e300
# expect: k in [0, 1e6] m/s²
name: bad
time: {duration: 2.0, dt: 0.01, log_every: 0.01}
controller: {k: 1e300}
leader: {name: l, start: {x: 0, y: 0}, path: {x: "t", y: "0"}}
followers:
  - {name: f, distance: 1, angle: 0, start: {x: -1, y: 0}}
