# A string of followers of followers to depth 8, each 1 m straight behind the robot it
# follows, the leader on a gentle S: how an error grows down a chain (docs/studies.md,
# "Strings"). Every robot starts on its slot at the path's speed and heading, so what the
# chain shows is amplification, not convergence from a bad start.
name: string-8
time: {duration: 30.0, dt: 0.001, log_every: 0.01}
robot: {lambda_v: 10.0, lambda_theta: 10.0}
controller: {v_max: 3.0, omega_max: 20.0}
disturbance: {v: "0.3*sin(2*t)", theta: "0.3*cos(3*t)"}
leader:
  name: r0
  start: {x: 0.0, y: 0.0, v: 0.5385164807, theta: 0.3805063771}
  path: {x: "0.5*t", y: "sin(0.2*t)"}
followers:
  - {name: r1, follows: r0, distance: 1.0, angle: 0.0,
     start: {x: -0.9284766909, y: -0.3713906764, v: 0.5385164807, theta: 0.3805063771}}
  - {name: r2, follows: r1, distance: 1.0, angle: 0.0,
     start: {x: -1.8569533818, y: -0.7427813527, v: 0.5385164807, theta: 0.3805063771}}
  - {name: r3, follows: r2, distance: 1.0, angle: 0.0,
     start: {x: -2.7854300727, y: -1.1141720291, v: 0.5385164807, theta: 0.3805063771}}
  - {name: r4, follows: r3, distance: 1.0, angle: 0.0,
     start: {x: -3.7139067635, y: -1.4855627054, v: 0.5385164807, theta: 0.3805063771}}
  - {name: r5, follows: r4, distance: 1.0, angle: 0.0,
     start: {x: -4.6423834544, y: -1.8569533818, v: 0.5385164807, theta: 0.3805063771}}
  - {name: r6, follows: r5, distance: 1.0, angle: 0.0,
     start: {x: -5.5708601453, y: -2.2283440581, v: 0.5385164807, theta: 0.3805063771}}
  - {name: r7, follows: r6, distance: 1.0, angle: 0.0,
     start: {x: -6.4993368362, y: -2.5997347345, v: 0.5385164807, theta: 0.3805063771}}
  - {name: r8, follows: r7, distance: 1.0, angle: 0.0,
     start: {x: -7.4278135271, y: -2.9711254108, v: 0.5385164807, theta: 0.3805063771}}
