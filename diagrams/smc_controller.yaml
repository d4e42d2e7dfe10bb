wiresim: 1
name: smc_controller
description: >
  Sliding mode control of the TWBMR on one aggregated surface (twbmr-model.md, "The paper's
  controllers, as checked"), with the paper's lambda_s and lambda_theta (Table 1).

  Surfaces (the paper's (8) and (23); x_d piecewise constant, theta_d = 0):
    e_x = x - x_d,  s_x = xdot + lambda_s*e_x,  s_theta = thetadot + lambda_theta*theta,
    S = s_theta + a*s_x.
  One input cannot hold two surfaces at zero; the paper's laws (21)-(22) and (30)-(31), each
  designed as if it alone drove Va and then summed, diverge (smc_paper_surfaces.yaml). Here a
  single law makes S slide.

  Equivalent control, worked out from the coupled pair of twbmr-model.md (theta the tilt from
  upright, F = 0: the disturbance is not measured). Write c = cos(theta), sn = sin(theta),
  J = Ip + Mp*l^2, beta = 2*Mw + 2*Iw/r^2 + Mp, m = Mp*l*c, det = beta*J - m^2, and
    f1 = -(2*ke*km/(R*r^2))*xdot - Mp*l*thetadot^2*sn     (row (2) without Va)
    f2 =  (2*ke*km/(R*r))*xdot + Mp*g*l*sn                 (row (1) without Va)
    k1 = 2*km/(R*r),  k2 = 2*km/R                          (their Va coefficients, k2 negated)
  Cramer's rule on [beta -m; -m J] [xdd; thdd] = [f1 + k1*Va; f2 - k2*Va] gives accelerations
  affine in Va:
    xdd  = p_x  + b_x*Va,      p_x  = (J*f1 + m*f2)/det,     b_x  = (J*k1 - m*k2)/det
    thdd = p_th + b_th*Va,     p_th = (beta*f2 + m*f1)/det,  b_th = (m*k1 - beta*k2)/det
  (upright: b_x = 0.08153, b_th = 0.24565, the B of (3)). Then
    dS/dt = thdd + lambda_theta*thetadot + a*(xdd + lambda_s*xdot)
          = [p_th + a*p_x + lambda_theta*thetadot + a*lambda_s*xdot] + (b_th + a*b_x)*Va,
  and dS/dt = 0 gives the equivalent control
    ueq = -(p_th + a*p_x + lambda_theta*thetadot + a*lambda_s*xdot) / (b_th + a*b_x),
  divided by the input gain of S, b_th + a*b_x (0.1641 upright for a = -1), not by one
  channel's gain. The switching law Va = ueq - k*sat(S/boundary) then gives
  dS/dt = -(b_th + a*b_x)*k*sat(S/boundary): outside the layer S*dS/dt <= -eta*|S| with
  eta = 0.1641*40.9 = 6.7 upright, the reaching condition (13). The input gain b_S =
  b_th + a*b_x vanishes at |theta| = 0.527 rad (a = -1), where the law is singular; a Stop ends
  the run (normally, like a fall) once b_S is down to a tenth of its upright value, at
  |theta| = 0.492 rad.
  Inputs: x, xdot, theta, thetadot, x_d. Outputs: Va, and the surfaces S, s_x, s_theta.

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
  lambda_theta: 10.246  # 1/s, Table 1
  a: -1                 # weight of s_x in S
  k: 40.9               # V, switching gain (Table 1's k_theta)
  boundary: 0.01        # boundary layer on S (0: the discontinuous sgn)
  J: Ip + Mp*l^2
  beta: 2*Mw + 2*Iw/r^2 + Mp
  ml: Mp*l
  c_x: 2*ke*km/(R*r^2)
  c_th: 2*ke*km/(R*r)
  k1: 2*km/(R*r)
  k2: 2*km/R
  mgl: Mp*g*l
  b_S_upright: ((ml*k1 - beta*k2) + a*(J*k1 - ml*k2)) / (beta*J - ml^2)

blocks:
  x: {type: Inport, width: 1}
  xdot: {type: Inport, width: 1}
  theta: {type: Inport, width: 1}
  thetadot: {type: Inport, width: 1}
  x_d: {type: Inport, width: 1}

  e_x: {type: Sum, signs: "+-"}
  s_x: {type: Fcn, inputs: 2, expr: "u1 + lambda_s*u2"}          # xdot, e_x
  s_theta: {type: Fcn, inputs: 2, expr: "u1 + lambda_theta*u2"}  # thetadot, theta
  S: {type: Fcn, inputs: 2, expr: "u1 + a*u2"}                   # s_theta, s_x

  # Drift and input gain of the two accelerations; inputs xdot, theta, thetadot (u1, u2, u3).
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
  b_S: {type: Fcn, inputs: 2, expr: "u2 + a*u1"}                  # b_x, b_th
  # u1 p_x, u2 p_th, u3 b_S, u4 xdot, u5 thetadot
  ueq:
    type: Fcn
    inputs: 5
    expr: "-(u2 + a*u1 + lambda_theta*u5 + a*lambda_s*u4) / u3"
  singular: {type: Fcn, expr: "0.1*b_S_upright - u"}
  singular_stop: {type: Stop}
  smc: {type: SlidingMode, gain: k, boundary: boundary}

  Va: {type: Outport}
  S_out: {type: Outport}
  s_x_out: {type: Outport}
  s_theta_out: {type: Outport}

connections:
  - x -> e_x.in1
  - x_d -> e_x.in2
  - xdot -> s_x.in1, p_x.in1, p_th.in1, ueq.in4
  - e_x -> s_x.in2
  - thetadot -> s_theta.in1, p_x.in3, p_th.in3, ueq.in5
  - theta -> s_theta.in2, p_x.in2, p_th.in2, b_x, b_th
  - s_theta -> S.in1, s_theta_out
  - s_x -> S.in2, s_x_out
  - p_x -> ueq.in1
  - p_th -> ueq.in2
  - b_x -> b_S.in1
  - b_th -> b_S.in2
  - b_S -> ueq.in3, singular
  - singular -> singular_stop
  - S -> smc.s, S_out
  - ueq -> smc.ueq
  - smc -> Va
