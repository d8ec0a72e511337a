# expect: not valid YAML
name: bad
time: {duration: 2.0
