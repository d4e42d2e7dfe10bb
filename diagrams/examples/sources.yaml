wiresim: 1
description: Every source block side by side (Sources family).
simulation: {stop_time: 3, output_interval: 0.05}
blocks:
  const: {type: Constant, value: [1, -1]}
  step:  {type: Step, time: 1, before: 0, after: 2}
  ramp:  {type: Ramp, slope: 0.5, start: 0.5}
  sine:  {type: Sine, amplitude: 2, frequency: 3, phase: pi/4, bias: 1}
  clock: {type: Clock}
  noise: {type: UniformNoise, minimum: -0.5, maximum: 0.5, seed: 7, sample_time: 0.2}
  scope: {type: Scope, inputs: [const, step, ramp, sine, clock, noise]}
connections:
  - const -> scope.const
  - step -> scope.step
  - ramp -> scope.ramp
  - sine -> scope.sine
  - clock -> scope.clock
  - noise -> scope.noise
