wiresim: 1
name: fig2_open_loop
description: >
  Figure 2 of the paper: the open-loop robot, Va = 0, released from a small tilt theta0. The
  nonlinear model (the TWBMR block, and the same model drawn from elementary blocks as Figure 1,
  fig1_twbmr_plant.yaml) against the linear model (3) as a StateSpace block. All three fall
  over: the linear model grows like exp(13.11*t) (its unstable pole, twbmr-model.md); the
  nonlinear ones reach the horizontal, |theta| = pi/2, at about 0.36 s and keep swinging
  through (the model has no floor). No Stop: showing both fall is the point.

parameters:
  # The parameter set of twbmr-model.md.
  Mp: 1.13
  Mw: 0.03
  Ip: 0.0041
  Iw: 0.000039
  l: 0.07
  r: 0.051
  km: 0.006123
  ke: 0.006087
  R: 3
  g: 9.8
  theta0: 0.05    # rad, the initial tilt from upright
  # Equation (3). alpha and beta as the paper defines them; A(4,2) corrected twice: r*beta
  # where the paper prints R*beta (twbmr-model.md), and r^2 in the denominator where it prints
  # r (docs/reproduction.md, equation (3)). Expected: alpha = 0.0055002,
  # beta = 1.2199884, A(2,3) = 11.148054, A(4,3) = 171.94055, B = [0, 0.0815334, 0, 0.2456464].
  beta: 2*Mw + 2*Iw/r^2 + Mp
  alpha: Ip*beta + 2*Mp*l^2*(Mw + Iw/r^2)
  a22: 2*km*ke*(Mp*l*r - Ip - Mp*l^2) / (R*r^2*alpha)
  a23: Mp^2*g*l^2 / alpha
  a42: 2*km*ke*(r*beta - Mp*l) / (R*r^2*alpha)
  a43: Mp*g*l*beta / alpha
  b2: 2*km*(Ip + Mp*l^2 - Mp*l*r) / (R*r*alpha)
  b4: 2*km*(Mp*l - r*beta) / (R*r*alpha)
  A: [[0, 1, 0, 0], [0, a22, a23, 0], [0, 0, 0, 1], [0, a42, a43, 0]]
  B: [[0], [b2], [0], [b4]]

simulation:
  stop_time: 0.5      # long enough to see both fall; the linear theta is 17.6 rad by then
  rel_tol: 1e-8
  abs_tol: 1e-10
  output_interval: 0.005

blocks:
  Va: {type: Constant, value: 0}
  nonlinear: {type: TWBMR, initial: [0, 0, theta0, 0]}
  fig1: {type: Subsystem, file: fig1_twbmr_plant.yaml, parameters: {theta0: theta0}}
  linear:
    type: StateSpace
    A: A
    B: B
    C: [[1, 0, 0, 0], [0, 0, 1, 0]]   # outputs x and theta, equation (4)
    D: 0
    initial: [0, 0, theta0, 0]
  lin_out: {type: Demux, outputs: 2}
  scope: {type: Scope, inputs: [x_nonlinear, theta_nonlinear, x_fig1, theta_fig1, x_linear,
                                theta_linear]}

connections:
  - Va -> nonlinear.Va, fig1.Va, linear
  - nonlinear.x -> scope.x_nonlinear
  - nonlinear.theta -> scope.theta_nonlinear
  - fig1.x -> scope.x_fig1
  - fig1.theta -> scope.theta_fig1
  - linear -> lin_out
  - lin_out.out1 -> scope.x_linear
  - lin_out.out2 -> scope.theta_linear
