#set k=2
wiresim: 1
parameters: {k: 1}
simulation: {stop_time: 1e6, output_interval: 1e-3, solver: rk4, step: 1e-3}
blocks:
  s: {type: Sine, frequency: k}
  x: {type: Integrator}
  scope: {type: Scope, inputs: [s, x]}
connections:
  - s -> x, scope.s
  - x -> scope.x
