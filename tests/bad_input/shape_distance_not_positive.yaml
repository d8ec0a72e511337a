# expect: shape_distance_not_positive.yaml:16:15:
# expect: followers[0].distance
# expect: 1 - t/2
# expect: at t = 2 s
# expect: in (0, 1e7] at every control instant
name: bad
time: {duration: 4.0, dt: 0.01, log_every: 0.01}
controller: {k: 4.0}
leader:
  name: leader
  start: {x: 0.0, y: 0.0, v: 0.5, theta: 0.0}
  path: {x: "t", y: "0"}
followers:
  - name: f1
    # the follower would pass through the leader and out the other side
    distance: "1 - t/2"
    angle: 0.0
    start: {x: -1.0, y: 0.0, v: 0.5, theta: 0.0}
