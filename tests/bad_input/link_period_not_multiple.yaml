# expect: followers[0].communication.period = 0.015
# expect: a whole number of control periods (dt = 0.01 s)
name: bad
time: {duration: 2.0, dt: 0.01, log_every: 0.01}
leader:
  name: leader
  start: {x: 0.0, y: 0.0, v: 0.5, theta: 0.0}
  path: {x: "t", y: "0"}
followers:
  - name: f1
    distance: 1.0
    angle: 0.0
    start: {x: -1.0, y: 0.0, v: 0.5, theta: 0.0}
    communication: {period: 0.015}
