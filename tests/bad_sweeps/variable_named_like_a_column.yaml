# expect: grid.law
# expect: has the name of a column results.csv always has
scene: ../../scenes/baseline_square.yaml
grid: {law: [sliding_mode, kanayama]}
template: {controller.law: "{law}"}
