wiresim: 1
simulation: {stop_time: 1}
blocks:
  s: {type: Sine, frequency: 2}
  d: {type: TransportDelay, delay: 1e-15}
  scope: {type: Scope, inputs: [d]}
connections:
  - s -> d
  - d -> scope.d
