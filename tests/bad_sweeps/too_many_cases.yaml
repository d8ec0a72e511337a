# expect: makes 1200000 cases
# expect: at most 1e6
scene: ../../scenes/paper_square_limited.yaml
grid: {controller.k: [1, 2, 3, 4, 5, 6]}
random: {samples: 200000}
