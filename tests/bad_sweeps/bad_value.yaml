# expect: grid.controller.k = -1 (case 1)
# expect: Violated constraint: k in [0, 1e6]
scene: ../../scenes/paper_square_limited.yaml
grid: {controller.k: [1, -1]}
