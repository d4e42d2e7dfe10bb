wiresim: 1
name: fig6_lyapunov
description: >
  Figure 6 of the paper: the Lyapunov functions V = 0.5*s^2 of the sliding surfaces over time,
  in the nominal run of Figure 5 (1 m step of x_d at t = 0, from rest upright), for the
  aggregated-surface SMC: V_x = 0.5*s_x^2 (the paper's (11)), V_theta = 0.5*s_theta^2 ((27))
  and V_S = 0.5*S^2 for the surface the law actually drives to zero, S = s_theta - s_x.
  V_S decreases monotonically to zero (reaching phase about 1.3 s, then sliding); V_x and
  V_theta are not monotone (each surface alone is not what the law holds at zero) and decay
  with the states. The PID-LQR has no such function (the paper says so too).

simulation:
  stop_time: 10
  rel_tol: 1e-6
  abs_tol: 1e-8
  output_interval: 0.01

blocks:
  smc: {type: Subsystem, file: loop_smc.yaml}
  lyapunov: {type: Scope, inputs: [V_x, V_theta, V_S]}

connections:
  - smc.V_x_out -> lyapunov.V_x
  - smc.V_theta_out -> lyapunov.V_theta
  - smc.V_S_out -> lyapunov.V_S
