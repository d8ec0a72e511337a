# expect: shape_angle_non_finite.yaml:16:12:
# expect: followers[0].angle
# expect: 0.5*log(3 - t)
# expect: is -inf at t = 3 s
# expect: finite and within ±1e7 at every control instant
name: bad
time: {duration: 4.0, dt: 0.01, log_every: 0.01}
controller: {k: 4.0}
leader:
  name: leader
  start: {x: 0.0, y: 0.0, v: 0.5, theta: 0.0}
  path: {x: "t", y: "0"}
followers:
  - name: f1
    distance: 1.0
    angle: "0.5*log(3 - t)"
    start: {x: -1.0, y: 0.0, v: 0.5, theta: 0.0}
