wiresim: 1
simulation: {stop_time: 2}
blocks:
  r: {type: Ramp}
  f: {type: Fcn, expr: 'sqrt(1 - u)'}
  g: {type: Gain, gain: 2}
  scope: {type: Scope, inputs: [y]}
connections:
  - r -> f
  - f -> g
  - g -> scope.y
