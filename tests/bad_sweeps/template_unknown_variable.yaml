# expect: template.disturbance.v
# expect: {amp} names no grid key
scene: ../../scenes/paper_square_limited.yaml
grid: {ampl: [1, 2]}
template: {disturbance.v: "{amp}*sin(t)"}
