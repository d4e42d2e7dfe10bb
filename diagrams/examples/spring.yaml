wiresim: 1
description: A mass on a spring, released from 1 m.
parameters:
  m: 2            # kg
  k: 8            # N/m
  w: sqrt(k / m)  # expressions see the names defined above them
simulation:
  stop_time: 5
  output_interval: 0.01
blocks:
  v:     {type: Integrator}
  x:     {type: Integrator, initial: 1}
  force: {type: Gain, gain: -k / m}
  scope: {type: Scope, inputs: [x, v]}
connections:
  - x -> force, scope.x
  - force -> v
  - v -> x, scope.v
