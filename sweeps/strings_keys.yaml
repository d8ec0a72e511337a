# Which of the paper's law's keys keep a string together (docs/studies.md, "Strings"): the
# switching gain k, the tanh slope and the surface slope lambda, on scenes/string_8.yaml.
name: strings-keys
scene: ../scenes/string_8.yaml
backends: [ideal]
grid:
  controller.k: [4, 8, 16]
  controller.switch_slope: [5, 20, 80]
  controller.lambda: [5, 10]
outputs: summary
