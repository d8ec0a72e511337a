# expect: shape_not_an_expression.yaml:14:15:
# expect: followers[0].distance
# expect: expected a number or an expression in t
# expect: 1 + tanh(t
name: bad
time: {duration: 4.0, dt: 0.01, log_every: 0.01}
controller: {k: 4.0}
leader:
  name: leader
  start: {x: 0.0, y: 0.0, v: 0.5, theta: 0.0}
  path: {x: "t", y: "0"}
followers:
  - name: f1
    distance: "1 + tanh(t"
    angle: 0.0
    start: {x: -1.0, y: 0.0, v: 0.5, theta: 0.0}
