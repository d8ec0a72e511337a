# Strings: followers of followers to depth 8 (scenes/string_8.yaml), each 1 m straight behind
# the robot it follows, the leader on a gentle S, d_v = 0.3 sin 2t and d_theta = 0.3 cos 3t,
# v_max 3, omega_max 20. Each law on every follower (the leader runs the paper's law), on the
# ideal model and on Bullet: the RMS error per depth says how each law passes an error down a
# chain (docs/studies.md, "Strings"; tools/studies/plot_strings.py draws it).
name: strings
scene: ../scenes/string_8.yaml
backends: [ideal, bullet]
grid:
  follower_law: [sliding_mode, kanayama, lpsi]
template:
  followers[*].controller.law: "{follower_law}"
outputs: summary
