# expect: set.durtion: is not a scene key
scene: ../../scenes/paper_square_limited.yaml
set: {durtion: 3}
grid: {controller.k: [1, 2]}
