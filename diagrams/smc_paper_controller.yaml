wiresim: 1
name: smc_paper_controller
description: >
  The paper's two sliding mode laws, each designed as if it alone drove Va, then summed as
  printed: (21)-(22) for the displacement and (30)-(31) for the tilt,
    Va = [ueq_x - k_sd*sgn(s_x)] + [ueq_theta - k_theta*sgn(s_theta)],
    s_x = xdot + lambda_s*(x - x_d),     s_theta = thetadot + lambda_theta*theta,
  Table 1's lambda_s = 8.186, k_sd = 160.851, lambda_theta = 10.246, k_theta = 40.9.
  The equivalent controls are (22) and (31) in volts: each channel's acceleration is written
  xdd = p_x + b_x*Va and thdd = p_th + b_th*Va (the coupled pair solved by Cramer's rule, as in
  smc_controller.yaml, where the formulas are derived), and each law cancels its own channel
  only:
    ueq_x     = -(p_x  + lambda_s*xdot) / b_x          (ds_x/dt = 0 if Va = ueq_x alone)
    ueq_theta = -(p_th + lambda_theta*thetadot) / b_th  (ds_theta/dt = 0 if Va = ueq_theta)
  The paper's f1-hat and f2-hat contain the other channel's acceleration; the closed form
  p_x, p_th is what they amount to (their misprints, e.g. xdot for xdd in f2-hat, aside), and
  its division by the channel's gain is what k_sd = (F_sd + eta)/(2*km*delta/(R*r)) implies.
  Summed, each law's full Va also drives the other channel: this diverges
  (smc_paper_surfaces.yaml). sgn is replaced by sat(s/boundary) with the same boundary layer as
  the aggregated controller, so the comparison is about the surfaces, not chattering
  (boundary 0 gives the discontinuous sgn of the paper; from rest at x = x_d, s_x starts at
  exactly zero and chatters at once, and the run fails by the max_consecutive_zero_crossings
  rule of blocks.md, exit status 1).
  Inputs: x, xdot, theta, thetadot, x_d. Outputs: Va, s_x, s_theta.

parameters:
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
  lambda_s: 8.186       # 1/s, Table 1
  k_sd: 160.851         # V, Table 1
  lambda_theta: 10.246  # 1/s, Table 1
  k_theta: 40.9         # V, Table 1
  boundary: 0.01
  J: Ip + Mp*l^2
  beta: 2*Mw + 2*Iw/r^2 + Mp
  ml: Mp*l
  c_x: 2*ke*km/(R*r^2)
  c_th: 2*ke*km/(R*r)
  k1: 2*km/(R*r)
  k2: 2*km/R
  mgl: Mp*g*l
  b_th_upright: (ml*k1 - beta*k2) / (beta*J - ml^2)

blocks:
  x: {type: Inport, width: 1}
  xdot: {type: Inport, width: 1}
  theta: {type: Inport, width: 1}
  thetadot: {type: Inport, width: 1}
  x_d: {type: Inport, width: 1}

  e_x: {type: Sum, signs: "+-"}
  s_x: {type: Fcn, inputs: 2, expr: "u1 + lambda_s*u2"}          # xdot, e_x
  s_theta: {type: Fcn, inputs: 2, expr: "u1 + lambda_theta*u2"}  # thetadot, theta

  # Inputs xdot, theta, thetadot (u1, u2, u3), as in smc_controller.yaml.
  p_x:
    type: Fcn
    inputs: 3
    expr: >-
      (J*(-c_x*u1 - ml*u3^2*sin(u2)) + ml*cos(u2)*(c_th*u1 + mgl*sin(u2)))
      / (beta*J - (ml*cos(u2))^2)
  p_th:
    type: Fcn
    inputs: 3
    expr: >-
      (beta*(c_th*u1 + mgl*sin(u2)) + ml*cos(u2)*(-c_x*u1 - ml*u3^2*sin(u2)))
      / (beta*J - (ml*cos(u2))^2)
  b_x: {type: Fcn, expr: "(J*k1 - ml*cos(u)*k2) / (beta*J - (ml*cos(u))^2)"}
  b_th: {type: Fcn, expr: "(ml*cos(u)*k1 - beta*k2) / (beta*J - (ml*cos(u))^2)"}
  ueq_x: {type: Fcn, inputs: 3, expr: "-(u1 + lambda_s*u3) / u2"}          # p_x, b_x, xdot
  ueq_theta: {type: Fcn, inputs: 3, expr: "-(u1 + lambda_theta*u3) / u2"}  # p_th, b_th, thd
  smc_x: {type: SlidingMode, gain: k_sd, boundary: boundary}          # (21)
  smc_theta: {type: SlidingMode, gain: k_theta, boundary: boundary}   # (30)
  u: {type: Sum, signs: "++"}
  # (31) divides by b_th, which vanishes at |theta| = acos(beta*k2/(Mp*l*k1)) = 0.6655 rad and
  # changes sign beyond: the tilt law is singular there, Va grows without bound and the solver
  # crawls. End the run (normally, as a fall) once b_th is down to a tenth of its upright value
  # 0.24565, at |theta| = 0.616 rad: nothing after that instant is meaningful.
  singular: {type: Fcn, expr: "0.1*b_th_upright - u"}
  singular_stop: {type: Stop}

  Va: {type: Outport}
  s_x_out: {type: Outport}
  s_theta_out: {type: Outport}

connections:
  - x -> e_x.in1
  - x_d -> e_x.in2
  - xdot -> s_x.in1, p_x.in1, p_th.in1, ueq_x.in3
  - e_x -> s_x.in2
  - thetadot -> s_theta.in1, p_x.in3, p_th.in3, ueq_theta.in3
  - theta -> s_theta.in2, p_x.in2, p_th.in2, b_x, b_th
  - p_x -> ueq_x.in1
  - b_x -> ueq_x.in2
  - p_th -> ueq_theta.in1
  - b_th -> ueq_theta.in2, singular
  - singular -> singular_stop
  - s_x -> smc_x.s, s_x_out
  - s_theta -> smc_theta.s, s_theta_out
  - ueq_x -> smc_x.ueq
  - ueq_theta -> smc_theta.ueq
  - smc_x -> u.in1
  - smc_theta -> u.in2
  - u -> Va
