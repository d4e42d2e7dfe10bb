wiresim: 1
description: >
  Gain scheduling with a lookup table. The plant y' = -y + b(y) u has a gain b that grows
  fourfold over its operating range (a table); the controller divides a PI law by the same
  table, so the loop behaves the same at every operating point: y' = -y + v.
parameters:
  levels: [0, 1, 2, 3]       # operating points (y)
  gains: [0.5, 1, 2, 4]      # the plant's gain b at each
simulation:
  stop_time: 8
  output_interval: 0.01
blocks:
  ref:      {type: Step, time: 0.5, after: 2}
  error:    {type: Sum, signs: "+-"}
  pi:       {type: PID, P: 2, I: 1}
  schedule: {type: Lookup1D, breakpoints: levels, table: gains, extrapolation: clip}
  control:  {type: Product, ops: "*/"}          # u = v / b(y)
  b:        {type: Lookup1D, breakpoints: levels, table: gains, extrapolation: clip}
  bu:       {type: Product}
  rhs:      {type: Sum, signs: "+-"}            # b(y) u - y
  y:        {type: Integrator}
  scope:    {type: Scope, inputs: [ref, y, u]}
connections:
  - ref -> error.in1, scope.ref
  - y -> error.in2, schedule, b, rhs.in2, scope.y
  - error -> pi
  - pi -> control.in1
  - schedule -> control.in2
  - control -> bu.in2, scope.u
  - b -> bu.in1
  - bu -> rhs.in1
  - rhs -> y
