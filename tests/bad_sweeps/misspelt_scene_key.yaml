# expect: grid.controler.k: is neither a scene key (did you mean 'controller'?)
scene: ../../scenes/paper_square_limited.yaml
grid: {controler.k: [1, 2]}
