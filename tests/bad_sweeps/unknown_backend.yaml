# expect: backends[1]: = "chrono": unknown backend; available: ideal, bullet, ode, mujoco
scene: ../../scenes/paper_square_limited.yaml
backends: [ideal, chrono]
grid: {controller.k: [1, 2]}
