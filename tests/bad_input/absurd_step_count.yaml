# expect: time: duration / dt = 1e+10 control steps
# expect: at most 1e9 steps
name: absurd
time: {duration: 1e7, dt: 0.001, log_every: 1000}
leader: {name: leader, start: {x: 0, y: 0, v: 0.5, theta: 0}, path: {x: "t", y: "0"}}
followers:
  - {name: f1, distance: 1, angle: 0, start: {x: -1, y: 0, v: 0.5, theta: 0}}
