# expect: random.draw.leader.start.x.uniform: low must be below high
scene: ../../scenes/paper_square_limited.yaml
random:
  samples: 2
  draw: {leader.start.x: {uniform: [2, 1]}}
