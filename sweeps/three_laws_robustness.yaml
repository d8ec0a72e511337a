# Three laws under the same disturbances, on the ideal model and two engines: the paper's
# sliding-mode law, Kanayama's tracking law and Desai's l-psi control (a follower law) hold
# the square formation of scenes/baseline_square.yaml under d = amp·sin t on both channels.
# The leader runs the paper's law in every case (lpsi cannot lead), so the rows differ only
# in the followers' law. Success = every robot within 0.05 m of its slot at the end
# (docs/studies.md, "Three laws").
name: three-laws-robustness
scene: ../scenes/baseline_square.yaml
backends: [ideal, bullet, ode]
set:
  time.duration: 30
  leader.controller.law: sliding_mode
grid:
  follower_law: [sliding_mode, kanayama, lpsi]
  amp: [0.0, 0.25, 0.5, 1.0, 2.0]
template:
  followers[*].controller.law: "{follower_law}"
  disturbance.v: "{amp}*sin(t)"
  disturbance.theta: "{amp}*sin(t)"
outputs: summary
