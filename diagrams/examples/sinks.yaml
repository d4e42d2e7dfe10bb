wiresim: 1
description: A ball dropped from 2 m; a Stop ends the run when it reaches the ground (Sinks and control of the run family).
simulation: {stop_time: 5, output_interval: 0.01}
blocks:
  g:      {type: Constant, value: -9.81}
  v:      {type: Integrator}
  h:      {type: Integrator, initial: 2}
  ground: {type: Gain, gain: -1}
  stop:   {type: Stop}
  unused: {type: Terminator}
  scope:  {type: Scope, inputs: [h, v], decimation: 2}
connections:
  - g -> v
  - v -> h, scope.v, unused
  - h -> ground, scope.h
  - ground -> stop
