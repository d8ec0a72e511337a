# expect: missing required key 'followers'
name: bad
time: {duration: 2.0, dt: 0.01, log_every: 0.01}
controller: {k: 4.0}
leader:
  name: leader
  start: {x: 0.0, y: 0.0, v: 0.5, theta: 0.0}
  path: {x: "t", y: "0"}
