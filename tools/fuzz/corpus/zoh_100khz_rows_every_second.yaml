wiresim: 1
simulation: {stop_time: 2, output_interval: 1}
blocks:
  s: {type: Sine, frequency: 3}
  z: {type: ZeroOrderHold, sample_time: 1e-5}
  x: {type: Integrator}
  scope: {type: Scope, inputs: [x]}
connections:
  - s -> z
  - z -> x
  - x -> scope.x
