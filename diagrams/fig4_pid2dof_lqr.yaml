wiresim: 1
name: fig4_pid2dof_lqr
description: >
  Beyond the paper: fig4_pid_lqr.yaml with the position PID D_x replaced by a PID2DOF with
  setpoint weights b = 1, c = 0, the same gains and the same tilt PID D_a:
    Va = -D_x(s)*(x - x_d) - D_a(s)*(theta - theta_d)     (fig4_pid_lqr.yaml)
  becomes
    Va = u_x - D_a(s)*(theta - theta_d),
    u_x = Kpx*(x_d - x) + Kix/s*(x_d - x) + Kdx*N*s/(s + N)*(0*x_d - x),
  i.e. the proportional and integral terms still act on the error (u_x = -D_x(s)*(x - x_d) for
  them), but the derivative acts on the measured x only. The reference x_d goes into the
  block's `ref`, the measured x into `y`; PID2DOF computes P (b ref - y) + ..., which is minus
  D_x's terms on x - x_d, hence Va's signs "+-".

  The loop (its poles, its disturbance rejection) is the same as fig4_pid_lqr.yaml's: only
  the response to x_d changes. The 1 m step of x_d at t = 1 no longer reaches Va through the
  derivative, so there is no kick of Kdx*N = -2962 V, and the overshoot that kick caused
  (0.41 m) goes; docs/reproduction.md compares the two runs.

parameters:
  Kpx: -14.34822879       # V/m
  Kix: -0.1               # V/(m s)
  Kdx: -29.47769969       # V s/m
  Kp_theta: 1599.989985   # V/rad
  Ki_theta: 0             # V/(rad s)
  Kd_theta: 123.8586368   # V s/rad
  N: 100                  # rad/s, derivative filter of both PIDs
  b: 1                    # setpoint weight of D_x's P term
  c: 0                    # setpoint weight of D_x's D term: 0, no derivative kick
  x_step: 1               # m
  step_time: 1            # s
  theta0: 0               # rad, initial tilt

simulation:
  stop_time: 10
  rel_tol: 1e-6
  abs_tol: 1e-8
  output_interval: 0.01

blocks:
  x_d: {type: Step, time: step_time, before: 0, after: x_step}
  theta_d: {type: Constant, value: 0}
  e_theta: {type: Sum, signs: "+-"}       # theta - theta_d
  D_x: {type: PID2DOF, P: Kpx, I: Kix, D: Kdx, N: N, b: b, c: c}
  D_a: {type: PID, P: Kp_theta, I: Ki_theta, D: Kd_theta, N: N}
  Va: {type: Sum, signs: "+-"}            # u_x - D_a*(theta - theta_d)
  robot: {type: TWBMR, initial: [0, 0, theta0, 0]}
  fall: {type: Fcn, expr: "abs(u) - pi/2"}
  stop: {type: Stop}
  scope: {type: Scope, inputs: [x_d, x, xdot, theta, thetadot, Va]}

connections:
  - x_d -> D_x.ref, scope.x_d
  - theta_d -> e_theta.in2
  - robot.x -> D_x.y, scope.x
  - robot.theta -> e_theta.in1, fall, scope.theta
  - robot.xdot -> scope.xdot
  - robot.thetadot -> scope.thetadot
  - e_theta -> D_a
  - D_x -> Va.in1
  - D_a -> Va.in2
  - Va -> robot.Va, scope.Va
  - fall -> stop
