# expect: scene: 
# expect: no_such_scene.yaml
scene: no_such_scene.yaml
grid: {controller.k: [1, 2]}
