# expect: nothing to sweep
scene: ../../scenes/paper_square_limited.yaml
backends: [ideal]
