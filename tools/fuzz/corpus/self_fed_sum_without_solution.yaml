wiresim: 1
simulation: {stop_time: 1}
blocks:
  c: {type: Constant, value: 1}
  s: {type: Sum, signs: '++'}
  scope: {type: Scope, inputs: [s]}
connections:
  - c -> s.in1
  - s -> s.in2, scope.s
