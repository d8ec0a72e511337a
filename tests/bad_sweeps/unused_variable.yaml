# expect: grid.amp
# expect: no template uses it
scene: ../../scenes/paper_square_limited.yaml
grid: {amp: [1, 2]}
