wiresim: 1
simulation: {stop_time: 1}
blocks:
  one: {type: Constant, value: 1}
  d: {type: Step, time: 0.5, before: 1, after: 0}
  q: {type: Product, ops: '*/'}
  scope: {type: Scope, inputs: [q]}
connections:
  - one -> q.in1
  - d -> q.in2
  - q -> scope.q
