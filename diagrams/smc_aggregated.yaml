wiresim: 1
name: smc_aggregated
description: >
  Sliding mode control on the aggregated surface S = s_theta + a*s_x (smc_controller.yaml,
  where the equivalent control is derived), lambda_s = 8.186, lambda_theta = 10.246, a = -1,
  switching gain 40.9 V, boundary layer 0.01, around the nonlinear robot. x_d is a 1 m step at
  t = step_time; the robot starts at rest upright (theta0 = 0). x settles at 1 m with theta
  back to zero within 10 s. A Stop on |theta| > pi/2 ends the run should the robot fall
  (try --set a=1, which makes the input gain of S vanish near upright).

parameters:
  lambda_s: 8.186
  lambda_theta: 10.246
  a: -1
  k: 40.9
  boundary: 0.01
  x_step: 1       # m
  step_time: 0    # s
  theta0: 0       # rad

simulation:
  stop_time: 10
  rel_tol: 1e-6
  abs_tol: 1e-8
  output_interval: 0.01

blocks:
  x_d: {type: Step, time: step_time, before: 0, after: x_step}
  robot: {type: TWBMR, initial: [0, 0, theta0, 0]}
  smc:
    type: Subsystem
    file: smc_controller.yaml
    parameters: {lambda_s: lambda_s, lambda_theta: lambda_theta, a: a, k: k, boundary: boundary}
  fall: {type: Fcn, expr: "abs(u) - pi/2"}
  stop: {type: Stop}
  scope: {type: Scope, inputs: [x_d, x, xdot, theta, thetadot, Va, S]}

connections:
  - x_d -> smc.x_d, scope.x_d
  - robot.x -> smc.x, scope.x
  - robot.xdot -> smc.xdot, scope.xdot
  - robot.theta -> smc.theta, fall, scope.theta
  - robot.thetadot -> smc.thetadot, scope.thetadot
  - smc.Va -> robot.Va, scope.Va
  - smc.S_out -> scope.S
  - fall -> stop
