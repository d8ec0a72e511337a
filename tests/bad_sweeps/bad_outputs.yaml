# expect: outputs: = "everything": expected summary or logs
scene: ../../scenes/paper_square_limited.yaml
grid: {controller.k: [1, 2]}
outputs: everything
