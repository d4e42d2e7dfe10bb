wiresim: 1
description: A PID loop around a transfer function, with a state-space model, a Pade and a transport delay of the same output (Continuous family).
parameters:
  T: 0.2
simulation: {stop_time: 10, output_interval: 0.01}
blocks:
  ref:   {type: Step, time: 1}
  err:   {type: Sum, signs: "+-"}
  pid:   {type: PID, P: 2, I: 1, D: 0.2, N: 50, upper: 5, lower: -5}
  plant: {type: TransferFcn, num: [1], den: [1, 2, 1]}
  ss:    {type: StateSpace, A: [[0, 1], [-1, -2]], B: [[0], [1]], C: [[1, 0]], D: 0}
  pade:  {type: PadeDelay, delay: T, order: 3}
  delay: {type: TransportDelay, delay: T}
  int:   {type: Integrator, upper: 3}
  scope: {type: Scope, inputs: [r, u, y, y_ss, y_pade, y_delay, int_limited]}
connections:
  - ref -> err.in1, scope.r
  - plant -> err.in2, scope.y, pade, delay, int
  - err -> pid
  - pid -> plant, ss, scope.u
  - ss -> scope.y_ss
  - pade -> scope.y_pade
  - delay -> scope.y_delay
  - int -> scope.int_limited
