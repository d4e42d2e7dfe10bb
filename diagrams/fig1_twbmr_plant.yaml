wiresim: 1
name: fig1_twbmr_plant
description: >
  Figure 1 of Abougarair and Elmolih (2020): the nonlinear TWBMR drawn from elementary blocks,
  equations (1) and (2) taken literally, each acceleration written in terms of the other. With
  theta the tilt from upright (theta = theta_p - pi, so sin(theta_p) = -sin(theta) and
  cos(theta_p) = -cos(theta)) they read
    thdd = gamma*[ (2*ke*km/(R*r))*xd - (2*km/R)*Va + Mp*g*l*sin(theta) + F*Z*cos(theta)
                   + Mp*l*cos(theta)*xdd ]                                           (1)
    xdd  = delta*[ -(2*ke*km/(R*r^2))*xd + (2*km/(R*r))*Va - Mp*l*thd^2*sin(theta) - F
                   + Mp*l*cos(theta)*thdd ]                                          (2)
  The products cos(theta)*xdd and cos(theta)*thdd are direct feedthrough, so xdd and thdd form
  an algebraic loop, which the engine solves by Newton's method at every evaluation
  (algebraic_loops: solve, the default). The TWBMR block computes the same thing with the 2x2
  system solved in closed form; tests/twbmr_test.cc checks that the two agree.
  Used as a Subsystem: inputs Va (V) and F (N, 0 when left unconnected), outputs x, xdot,
  theta, thetadot; every parameter below can be overridden per use.

parameters:
  # The parameter set of twbmr-model.md (Ooi, 2003), which reproduces the paper's (39).
  Mp: 1.13        # kg, body mass
  Mw: 0.03        # kg, wheel mass
  Ip: 0.0041      # kg m^2, body inertia
  Iw: 0.000039    # kg m^2, wheel inertia
  l: 0.07         # m, wheel axle to the body's centre of gravity
  r: 0.051        # m, wheel radius
  km: 0.006123    # N m/A, motor torque constant
  ke: 0.006087    # V s/rad, back-EMF constant
  R: 3            # ohm, motor resistance
  g: 9.8          # m/s^2
  Z: 0            # m, height at which F acts
  # Initial state.
  x0: 0           # m
  xdot0: 0        # m/s
  theta0: 0       # rad, tilt from upright
  thetadot0: 0    # rad/s
  # The paper's gamma and delta.
  gamma: 1 / (Ip + Mp*l^2)
  delta: 1 / (2*Mw + Mp + 2*Iw/r^2)

blocks:
  Va: {type: Inport, width: 1}
  F: {type: Inport, width: 1, default: 0}

  # The four integrators: xdd -> xd -> x, thdd -> thd -> theta.
  int_xdd: {type: Integrator, initial: xdot0}
  int_xd: {type: Integrator, initial: x0}
  int_thdd: {type: Integrator, initial: thetadot0}
  int_thd: {type: Integrator, initial: theta0}
  sin_theta: {type: Fcn, expr: "sin(u)"}
  cos_theta: {type: Fcn, expr: "cos(u)"}

  # Equation (1), the tilt.
  th_backemf: {type: Gain, gain: 2*ke*km/(R*r)}     # on xd
  th_motor: {type: Gain, gain: 2*km/R}              # on Va, subtracted
  th_gravity: {type: Gain, gain: Mp*g*l}            # on sin(theta)
  th_F_cos: {type: Product, ops: "**"}              # F*cos(theta)
  th_F_arm: {type: Gain, gain: Z}
  th_cos_xdd: {type: Product, ops: "**"}            # cos(theta)*xdd
  th_coupling: {type: Gain, gain: Mp*l}
  th_sum: {type: Sum, signs: "+-+++"}
  th_gamma: {type: Gain, gain: gamma}               # -> thdd

  # Equation (2), the position.
  x_backemf: {type: Gain, gain: 2*ke*km/(R*r^2)}    # on xd, subtracted
  x_motor: {type: Gain, gain: 2*km/(R*r)}           # on Va
  x_thd2_sin: {type: Product, ops: "***"}           # thd*thd*sin(theta)
  x_centripetal: {type: Gain, gain: Mp*l}           # subtracted
  x_cos_thdd: {type: Product, ops: "**"}            # cos(theta)*thdd
  x_coupling: {type: Gain, gain: Mp*l}
  x_sum: {type: Sum, signs: "-+--+"}                # F enters subtracted
  x_delta: {type: Gain, gain: delta}                # -> xdd

  x: {type: Outport}
  xdot: {type: Outport}
  theta: {type: Outport}
  thetadot: {type: Outport}

connections:
  - int_xdd -> int_xd, th_backemf, x_backemf, xdot
  - int_xd -> x
  - int_thdd -> int_thd, x_thd2_sin.in1, x_thd2_sin.in2, thetadot
  - int_thd -> sin_theta, cos_theta, theta
  - sin_theta -> th_gravity, x_thd2_sin.in3
  - cos_theta -> th_F_cos.in2, th_cos_xdd.in1, x_cos_thdd.in1
  - Va -> th_motor, x_motor
  - F -> th_F_cos.in1, x_sum.in4

  - th_backemf -> th_sum.in1
  - th_motor -> th_sum.in2
  - th_gravity -> th_sum.in3
  - th_F_cos -> th_F_arm
  - th_F_arm -> th_sum.in4
  - th_cos_xdd -> th_coupling
  - th_coupling -> th_sum.in5
  - th_sum -> th_gamma
  - th_gamma -> int_thdd, x_cos_thdd.in2

  - x_backemf -> x_sum.in1
  - x_motor -> x_sum.in2
  - x_thd2_sin -> x_centripetal
  - x_centripetal -> x_sum.in3
  - x_cos_thdd -> x_coupling
  - x_coupling -> x_sum.in5
  - x_sum -> x_delta
  - x_delta -> int_xdd, th_cos_xdd.in2
