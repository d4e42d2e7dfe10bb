wiresim: 1
simulation: {stop_time: 1, solver: rk4}
blocks:
  a: {type: Step, time: 1e-15}
  x: {type: Integrator}
  scope: {type: Scope, inputs: [x]}
connections:
  - a -> x
  - x -> scope.x
