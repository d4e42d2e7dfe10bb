wiresim: 1
name: bouncing_ball
description: >
  Simulink's bouncing ball as one diagram. The velocity integrator is reset when the height
  falls through zero, to -e times its own state port (the velocity just before the impact),
  which has no feedthrough, so there is no algebraic loop. Impacts are located zero
  crossings; the k-th comes at t1 (1 + 2 e (1 - e^(k-1)) / (1 - e)), t1 = sqrt(2 h0 / g).
parameters:
  g: 9.81      # m/s^2
  restitution_coefficient: 0.8
  h0: 10       # m, dropped from rest
simulation:
  stop_time: 11.5   # ten impacts; the bounces accumulate at 12.86 s (a Zeno point)
  # An impact is located where the integrated height is zero, so its time is as accurate as
  # the height: about 5e-7 s at the default rel_tol 1e-6, 1e-10 s here.
  rel_tol: 1e-10
  abs_tol: 1e-12
blocks:
  gravity: {type: Constant, value: -g}
  velocity: {type: Integrator, reset: falling, external_initial: true, state_port: true}
  height: {type: Integrator, initial: h0}
  restitution: {type: Gain, gain: -restitution_coefficient}
  scope: {type: Scope, inputs: [height, velocity]}
connections:
  - gravity -> velocity.in
  - velocity.out -> height.in, scope.velocity
  - height -> velocity.reset, scope.height
  - velocity.state -> restitution
  - restitution -> velocity.x0
