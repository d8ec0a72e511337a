# expect: random.samples: = 2.5
scene: ../../scenes/paper_square_limited.yaml
random: {samples: 2.5}
