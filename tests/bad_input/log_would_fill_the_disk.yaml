# expect: log_would_fill_the_disk.yaml:5:7: time.log_every = 0.01:
# expect: the run would log about
# expect: GB are free for
name: endless
time: {duration: 1e7, dt: 0.01, log_every: 0.01}
leader: {name: leader, start: {x: 0, y: 0, v: 0.5, theta: 0}, path: {x: "t", y: "0"}}
followers:
  - {name: f1, distance: 1, angle: 0, start: {x: -1, y: 0, v: 0.5, theta: 0}}
  - {name: f2, distance: 2, angle: 0, start: {x: -2, y: 0, v: 0.5, theta: 0}}
  - {name: f3, distance: 3, angle: 0, start: {x: -3, y: 0, v: 0.5, theta: 0}}
  - {name: f4, distance: 4, angle: 0, start: {x: -4, y: 0, v: 0.5, theta: 0}}
  - {name: f5, distance: 5, angle: 0, start: {x: -5, y: 0, v: 0.5, theta: 0}}
