# expect: grid.controller.k: expected a non-empty list of values
scene: ../../scenes/paper_square_limited.yaml
grid: {controller.k: []}
