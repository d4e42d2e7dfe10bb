wiresim: 1
description: Two sample rates in one diagram (Discrete family).
simulation: {stop_time: 2, output_interval: 0.05}
blocks:
  sine:  {type: Sine, frequency: 3}
  zoh:   {type: ZeroOrderHold, sample_time: 0.25}
  delay: {type: UnitDelay, sample_time: 0.1, initial: 0}
  scope: {type: Scope, inputs: [u, held, delayed]}
connections:
  - sine -> zoh, delay, scope.u
  - zoh -> scope.held
  - delay -> scope.delayed
