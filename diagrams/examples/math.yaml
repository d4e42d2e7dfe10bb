wiresim: 1
description: Math and routing blocks on a sine and a cosine (Math and routing family).
parameters:
  K: [[1, 0.5], [0, 2]]
simulation: {stop_time: 6.3, output_interval: 0.05}
blocks:
  s:     {type: Sine}
  c:     {type: Sine, phase: pi/2}
  two:   {type: Constant, value: 2}
  mux:   {type: Mux, inputs: 2}
  gain:  {type: Gain, gain: K}
  demux: {type: Demux, outputs: 2}
  sum:   {type: Sum, signs: "+-"}
  prod:  {type: Product, ops: "*/"}
  fcn:   {type: Fcn, expr: "u1^2 + u2^2", inputs: 2}
  abs:   {type: Abs}
  sign:  {type: Sign}
  sat:   {type: Saturation, upper: 0.5, lower: -0.5}
  scope: {type: Scope, inputs: [Ku, Ku1, Ku2, s_minus_c, s_over_2, one, abs, sign, sat]}
connections:
  - s -> mux.in1, sum.in1, prod.in1, fcn.in1, abs, sign, sat
  - c -> mux.in2, sum.in2, fcn.in2
  - two -> prod.in2
  - mux -> gain
  - gain -> demux, scope.Ku
  - demux.out1 -> scope.Ku1
  - demux.out2 -> scope.Ku2
  - sum -> scope.s_minus_c
  - prod -> scope.s_over_2
  - fcn -> scope.one
  - abs -> scope.abs
  - sign -> scope.sign
  - sat -> scope.sat
