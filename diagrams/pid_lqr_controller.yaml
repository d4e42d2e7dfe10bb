wiresim: 1
name: pid_lqr_controller
description: >
  The parallel double-loop PID of the paper's Figure 4 and equation (36),
    Va = -D_x(s)*(x - x_d) - D_a(s)*(theta - theta_d),   D(s) = Kp + Ki/s + Kd*N*s/(s + N),
  the errors taken as measured minus desired, as (36) is printed. theta_d = 0 (upright).
  Used as a Subsystem by fig5..fig8; fig4_pid_lqr.yaml draws the same loop in full. The
  default gains are the LQR design of tools/analysis/pid_lqr.cc (see fig4_pid_lqr.yaml for
  where they come from); a parent overrides them through `parameters:`.

parameters:
  Kpx: -14.34822879
  Kix: -0.1
  Kdx: -29.47769969
  Kp_theta: 1599.989985
  Ki_theta: 0
  Kd_theta: 123.8586368
  N: 100          # rad/s, derivative filter (the PID block's default, as Simulink's)

blocks:
  x: {type: Inport, width: 1}
  theta: {type: Inport, width: 1}
  x_d: {type: Inport, width: 1}
  theta_d: {type: Constant, value: 0}
  e_x: {type: Sum, signs: "+-"}          # x - x_d
  e_theta: {type: Sum, signs: "+-"}      # theta - theta_d
  D_x: {type: PID, P: Kpx, I: Kix, D: Kdx, N: N}
  D_a: {type: PID, P: Kp_theta, I: Ki_theta, D: Kd_theta, N: N}
  u: {type: Sum, signs: "--"}            # (36): u = -D_x e_x - D_a e_theta
  Va: {type: Outport}

connections:
  - x -> e_x.in1
  - x_d -> e_x.in2
  - theta -> e_theta.in1
  - theta_d -> e_theta.in2
  - e_x -> D_x
  - e_theta -> D_a
  - D_x -> u.in1
  - D_a -> u.in2
  - u -> Va
