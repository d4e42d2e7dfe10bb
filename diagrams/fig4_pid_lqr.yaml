wiresim: 1
name: fig4_pid_lqr
description: >
  Figure 4 of the paper: the parallel double-loop PID (36) around the nonlinear robot,
    Va = -D_x(s)*(x - x_d) - D_a(s)*(theta - theta_d),  D(s) = Kp + Ki/s + Kd*N*s/(s + N),
  x_d a 1 m step at t = step_time, theta_d = 0, the robot at rest upright at the start.

  Gains. Table 1's PID-LQR gains do not stabilize this model (twbmr-model.md: the linear
  closed loop has a pole at +11.24 in this sign convention, +16.0 and +4.56 with the errors
  reversed). The defaults below are the LQR design of tools/analysis/pid_lqr.cc, section 4 of
  the paper done properly: state z = [x - x_d, xdot, theta, thetadot, integral of (x - x_d)],
  Q = diag(200, 300, 100, 1, 0.01), R = 1, u = -K z read term by term as the two PIDs
  (K = [-14.348, -29.478, 1599.99, 123.859, -0.1]: Kpx = K1, Kdx = K2, Kp_theta = K3,
  Kd_theta = K4, Kix = K5; Ki_theta is free because the integral of theta is not
  controllable, and is 0). Linear closed-loop poles -13.29, -12.97, -0.886 +- 0.375i, -0.0071.
  Numbers from `LqrReportYaml(DefaultPidLqrOptions())` of that library.

  Table 1's gains, to see them fail (the Stop ends the run when |theta| reaches pi/2):
    wiresim run diagrams/fig4_pid_lqr.yaml --set Kpx=300 --set Kix=50 --set Kdx=20
      --set Kp_theta=85.1 --set Ki_theta=30.25 --set Kd_theta=10.17
  or diagrams/fig4_pid_lqr_table1.yaml, which is this diagram with those gains.

  The PIDs act on the errors, as Figure 4 draws them, so the step of x_d reaches Va through
  D_x's filtered derivative: a kick of Kdx*N*(step) volts decaying in 1/N s.

parameters:
  Kpx: -14.34822879       # V/m
  Kix: -0.1               # V/(m s)
  Kdx: -29.47769969       # V s/m
  Kp_theta: 1599.989985   # V/rad
  Ki_theta: 0             # V/(rad s)
  Kd_theta: 123.8586368   # V s/rad
  N: 100                  # rad/s, derivative filter of both PIDs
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
  e_x: {type: Sum, signs: "+-"}           # x - x_d
  e_theta: {type: Sum, signs: "+-"}       # theta - theta_d
  D_x: {type: PID, P: Kpx, I: Kix, D: Kdx, N: N}
  D_a: {type: PID, P: Kp_theta, I: Ki_theta, D: Kd_theta, N: N}
  Va: {type: Sum, signs: "--"}            # (36)
  robot: {type: TWBMR, initial: [0, 0, theta0, 0]}
  fall: {type: Fcn, expr: "abs(u) - pi/2"}
  stop: {type: Stop}
  scope: {type: Scope, inputs: [x_d, x, xdot, theta, thetadot, Va]}

connections:
  - x_d -> e_x.in2, scope.x_d
  - theta_d -> e_theta.in2
  - robot.x -> e_x.in1, scope.x
  - robot.theta -> e_theta.in1, fall, scope.theta
  - robot.xdot -> scope.xdot
  - robot.thetadot -> scope.thetadot
  - e_x -> D_x
  - e_theta -> D_a
  - D_x -> Va.in1
  - D_a -> Va.in2
  - Va -> robot.Va, scope.Va
  - fall -> stop
