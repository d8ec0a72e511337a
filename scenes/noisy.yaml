# The limited paper square with noisy sensors: every robot measures its position to 1 cm,
# its heading to 0.005 rad, its speed to 2 cm/s and its heading rate to 0.01 rad/s (standard
# deviations, independent at each 1 ms control instant). The sliding-mode law uses the noisy
# values and the followers receive them. Under bullet the formation holds within a few
# centimetres. On the ideal model it breaks up: the leader's position noise moves its heading
# command, the model's exact heading rate λθ(θc − θ) passes that jitter on at λθ times its size,
# and the followers' slot accelerations (the −θ̇² R q term) amplify it; a gyro on a body (bullet)
# sees the filtered rate. The followers' own noise alone does no harm (scenes/README.md).
name: noisy
time: {duration: 60.0, dt: 0.001, log_every: 0.01}
robot: {lambda_v: 10.0, lambda_theta: 10.0}
controller:
  lambda: 5.0
  k: 4.0
  switch: tanh
  switch_slope: 5.0
  v_min: 0.05
  v_max: 3.0
  omega_max: 20.0
disturbance: {v: "sin(t)", theta: "sin(t)"}
sensing: {position: 0.01, heading: 0.005, speed: 0.02, heading_rate: 0.01, seed: 1}
leader:
  name: leader
  start: {x: 4.0, y: 1.0, v: 0.5, theta: 0.7853981634}
  path: {x: "-5*sin(t/5)", y: "t/5"}
followers:
  - name: f1
    distance: 1.4142135624
    angle: 0.7853981634
    start: {x: 2.0, y: 0.0, v: 0.6, theta: 0.1}
  - name: f2
    distance: 1.4142135624
    angle: -0.7853981634
    start: {x: 4.0, y: -3.0, v: 0.1, theta: -0.2}
  - name: f3
    distance: 2.0
    angle: 0.0
    start: {x: 5.0, y: -2.0, v: 0.3, theta: -0.3}
