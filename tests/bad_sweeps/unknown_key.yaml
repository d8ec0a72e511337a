# expect: :4:1: grdi: unknown key (did you mean 'grid'?)
name: bad
scene: ../../scenes/paper_square_limited.yaml
grdi: {controller.k: [1, 2]}
