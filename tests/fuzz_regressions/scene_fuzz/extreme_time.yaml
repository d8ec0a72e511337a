name: x
time: {duration: 1e308, dt: 1e-308}
