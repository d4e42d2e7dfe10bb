wiresim: 1
simulation: {stop_time: 1}
blocks:
  r: {type: Ramp, start: 0.5}
  s: {type: Step, time: 0.5000000000000001}
  m: {type: Product, ops: '**'}
  scope: {type: Scope, inputs: [m]}
connections:
  - r -> m.in1
  - s -> m.in2
  - m -> scope.m
