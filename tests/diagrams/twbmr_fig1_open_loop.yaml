wiresim: 1
name: twbmr_fig1_open_loop
description: >
  Test (tests/twbmr_test.cc): the elementary-block plant of Figure 1
  (diagrams/fig1_twbmr_plant.yaml, an algebraic loop solved by Newton) next to the TWBMR block
  (the pair solved in closed form), same open-loop inputs: a sinusoidal Va, a disturbance
  force F acting at height Z (so every term of (1)-(2) is exercised), from a small tilt and a
  nonzero velocity. Tight tolerances so that the solver's error does not mask a difference.

parameters:
  Z: 0.1
  initial: [0.1, 0.2, 0.05, -0.3]

simulation:
  stop_time: 0.4
  rel_tol: 1e-12
  abs_tol: 1e-14
  output_interval: 0.01

blocks:
  Va: {type: Sine, amplitude: 3, frequency: 7, phase: 0.3}
  F: {type: Sine, amplitude: 0.5, frequency: 3}
  block: {type: TWBMR, Z: Z, initial: initial}
  fig1:
    type: Subsystem
    file: ../../diagrams/fig1_twbmr_plant.yaml
    parameters: {Z: Z, x0: 0.1, xdot0: 0.2, theta0: 0.05, thetadot0: -0.3}
  scope:
    type: Scope
    inputs: [x_b, xdot_b, theta_b, thetadot_b, x_f, xdot_f, theta_f, thetadot_f]

connections:
  - Va -> block.Va, fig1.Va
  - F -> block.F, fig1.F
  - block.x -> scope.x_b
  - block.xdot -> scope.xdot_b
  - block.theta -> scope.theta_b
  - block.thetadot -> scope.thetadot_b
  - fig1.x -> scope.x_f
  - fig1.xdot -> scope.xdot_f
  - fig1.theta -> scope.theta_f
  - fig1.thetadot -> scope.thetadot_f
