# expect: random.draw.leader.start.x.gauss: unknown distribution
scene: ../../scenes/paper_square_limited.yaml
random:
  samples: 2
  draw: {leader.start.x: {gauss: [0, 1]}}
