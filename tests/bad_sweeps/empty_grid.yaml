# expect: grid: is empty
scene: ../../scenes/paper_square_limited.yaml
grid: {}
