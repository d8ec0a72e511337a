# expect: physics.ode_solver
# expect: "fast"
name: bad
time: {duration: 2.0, dt: 0.01, log_every: 0.01}
controller: {k: 4.0}
physics: {ode_solver: fast}
leader:
  name: leader
  start: {x: 0.0, y: 0.0, v: 0.5, theta: 0.0}
  path: {x: "t", y: "0"}
followers:
  - name: f1
    distance: 1.0
    angle: 0.0
    start: {x: -1.0, y: 0.0, v: 0.5, theta: 0.0}
  - name: f2
    distance: 1.0
    angle: 1.5707963
    start: {x: 0.0, y: -1.0, v: 0.5, theta: 0.0}
