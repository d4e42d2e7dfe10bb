wiresim: 1
simulation: {stop_time: 1}
blocks:
  a: {type: Step, time: 0.3}
  b: {type: Step, time: '0.1*3', after: -1}
  s: {type: Sum, signs: '++'}
  x: {type: Integrator}
  scope: {type: Scope, inputs: [s, x]}
connections:
  - a -> s.in1
  - b -> s.in2
  - s -> x, scope.s
  - x -> scope.x
