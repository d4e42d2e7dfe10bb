wiresim: 1
name: smc_paper_surfaces
description: >
  The paper's sliding mode controller as printed: the displacement law (21)-(22) and the tilt
  law (30)-(31), each designed as if it alone drove Va, summed (smc_paper_controller.yaml),
  with Table 1's parameters. Released from theta0 = 0.05 rad with x_d = 0, it diverges: the
  robot falls and the Stop on |theta| > pi/2 ends the run (exit status 0) well before
  stop_time. Compare smc_aggregated.yaml, one surface S = s_theta - s_x, which works.

parameters:
  theta0: 0.05    # rad
  x_step: 0       # m, the reference x_d (a step at step_time)
  step_time: 0
  boundary: 0.01

simulation:
  stop_time: 10
  rel_tol: 1e-6
  abs_tol: 1e-8
  output_interval: 0.01

blocks:
  x_d: {type: Step, time: step_time, before: 0, after: x_step}
  robot: {type: TWBMR, initial: [0, 0, theta0, 0]}
  smc: {type: Subsystem, file: smc_paper_controller.yaml, parameters: {boundary: boundary}}
  fall: {type: Fcn, expr: "abs(u) - pi/2"}
  stop: {type: Stop}
  scope: {type: Scope, inputs: [x_d, x, xdot, theta, thetadot, Va, s_x, s_theta]}

connections:
  - x_d -> smc.x_d, scope.x_d
  - robot.x -> smc.x, scope.x
  - robot.xdot -> smc.xdot, scope.xdot
  - robot.theta -> smc.theta, fall, scope.theta
  - robot.thetadot -> smc.thetadot, scope.thetadot
  - smc.Va -> robot.Va, scope.Va
  - smc.s_x_out -> scope.s_x
  - smc.s_theta_out -> scope.s_theta
  - fall -> stop
