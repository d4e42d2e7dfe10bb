wiresim: 1
name: from_file
description: >
  A first-order plant driven by a measured input: FromFile reads measured_input.csv (a
  header row and a time column, as a Scope's CSV has), interpolating linearly between the
  samples; the two rows at 0.5 s and at 5 s are jumps. Every file time is a time event.
parameters:
  tau: 0.4   # s
simulation: {stop_time: 8}
blocks:
  measured: {type: FromFile, file: measured_input.csv, columns: [voltage]}
  plant: {type: TransferFcn, num: [1], den: [tau, 1]}
  scope: {type: Scope, inputs: [u, y]}
connections:
  - measured -> plant, scope.u
  - plant -> scope.y
