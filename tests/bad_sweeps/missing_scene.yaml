# expect: missing required key 'scene'
name: bad
grid: {controller.k: [1, 2]}
