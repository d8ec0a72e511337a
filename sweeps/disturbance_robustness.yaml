# Does the sliding-mode law reject bounded disturbances when its gain k exceeds the bound?
# (paper Section III-B: with |d| <= amp, k > amp keeps the sliding surface attractive.)
# Success = every robot within 0.05 m of its slot at the end, per grid point of k x amp,
# on the paper's ideal model and on Bullet physics.
name: disturbance-robustness
scene: ../scenes/paper_square_limited.yaml
backends: [ideal, bullet]
set:
  time.duration: 30
grid:
  controller.k: [1, 2, 4, 8]
  amp: [0.0, 0.5, 1.0, 2.0, 4.0]   # no scene key: a variable the templates use
template:
  disturbance.v: "{amp}*sin(t)"
  disturbance.theta: "{amp}*sin(t)"
outputs: summary
