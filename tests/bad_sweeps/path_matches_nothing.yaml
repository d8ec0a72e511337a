# expect: grid.followers[5].distance
# expect: followers[5] matches nothing: followers has 3 entries
scene: ../../scenes/paper_square_limited.yaml
grid:
  followers[5].distance: [1, 2]
