wiresim: 1
simulation: {stop_time: 1}
blocks:
  s: {type: Sine}
  z: {type: ZeroOrderHold, sample_time: 1e-300}
  scope: {type: Scope, inputs: [z]}
connections:
  - s -> z
  - z -> scope.z
