# expect: not valid YAML
scene: ../../scenes/paper_square_limited.yaml
grid: {controller.k: [1, 2}
