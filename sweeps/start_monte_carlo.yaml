# From random start headings and speeds, how often does each low-speed / direction variant
# of the law converge under physics, and how often does physics end in a different formation
# mode (mirrored slots, reversing, ...) than the ideal model? The `compare` rows count the
# comparison's differences per case.
name: start-monte-carlo
scene: ../scenes/paper_square_limited.yaml
backends: [ideal, bullet]
set:
  time.duration: 30
grid:
  controller.low_speed: [paper, hysteresis]
  controller.direction: [both, forward]
random:
  samples: 25
  seed: 7
  draw:
    followers[*].start.theta: {uniform: [-3.14159, 3.14159]}
    followers[*].start.v: {uniform: [0.0, 1.0]}
outputs: summary
