# expect: backends[1]: = "mujoco": unknown backend; available: ideal, bullet
scene: ../../scenes/paper_square_limited.yaml
backends: [ideal, mujoco]
grid: {controller.k: [1, 2]}
