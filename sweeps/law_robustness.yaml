# Does the paper's robust law hold the formation where the classic baseline does not?
# The square formation of scenes/baseline_square.yaml under d = amp·sin t on both channels, run
# by the sliding-mode law (gain k = 4·scale) and by Kanayama's tracking law (gains
# k_x = 2·scale, k_y = 4·scale, k_theta = 4·scale), on the ideal model and on Bullet physics.
# Success = every robot within 0.05 m of its slot at the end (docs/studies.md).
name: law-robustness
scene: ../scenes/baseline_square.yaml
backends: [ideal, bullet]
set:
  time.duration: 30
grid:
  which_law: [sliding_mode, kanayama]
  scale: [0.5, 1, 2]
  amp: [0.0, 0.5, 1.0, 2.0]
template:
  controller.law: "{which_law}"
  controller.sliding_mode.k: "4*{scale}"
  controller.kanayama.k_x: "2*{scale}"
  controller.kanayama.k_y: "4*{scale}"
  controller.kanayama.k_theta: "4*{scale}"
  disturbance.v: "{amp}*sin(t)"
  disturbance.theta: "{amp}*sin(t)"
outputs: summary
