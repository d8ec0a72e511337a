# backend: bullet
# expect: urdf_three_wheels.yaml:8:
# expect: three_wheels.urdf: 3 candidate wheels (joints 'wheel_left_joint', 'wheel_right_joint', 'wheel_front_joint')
name: bad
time: {duration: 2.0, dt: 0.01, log_every: 0.01}
leader: {name: leader, start: {x: 0, y: 0}, path: {x: "0.1*t", y: "0"}}
followers:
  - {name: f1, distance: 0.5, angle: 0.0, start: {x: -0.5, y: 0}, model: models/three_wheels.urdf}
