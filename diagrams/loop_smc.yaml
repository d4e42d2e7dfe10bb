wiresim: 1
name: loop_smc
description: >
  The closed loop of the experiments (Figures 5-8) with the sliding mode controller on the
  aggregated surface (smc_controller.yaml): x_d a step of x_step at step_time, the robot
  (TWBMR block) from rest with tilt theta0, x and theta fed back through feedback_path.yaml
  (delay and noise off by default), the velocities fed back as they are. A Stop ends the run
  if |theta| reaches pi/2. The scope records the states, Va, the surfaces and the Lyapunov
  functions V = 0.5*s^2 of the paper's (11) and (27) and of S. Outputs: x, theta, Va, and the
  Lyapunov functions V_S, V_x, V_theta.

parameters:
  x_step: 1
  step_time: 0
  theta0: 0
  fb_delay: 0
  noise: 0
  seed_x: 1
  seed_theta: 2
  lambda_s: 8.186
  lambda_theta: 10.246
  a: -1
  k: 40.9
  boundary: 0.01

blocks:
  x_d: {type: Step, time: step_time, before: 0, after: x_step}
  robot: {type: TWBMR, initial: [0, 0, theta0, 0]}
  feedback:
    type: Subsystem
    file: feedback_path.yaml
    parameters: {fb_delay: fb_delay, noise: noise, seed_x: seed_x, seed_theta: seed_theta}
  smc:
    type: Subsystem
    file: smc_controller.yaml
    parameters: {lambda_s: lambda_s, lambda_theta: lambda_theta, a: a, k: k, boundary: boundary}
  V_S: {type: Fcn, expr: "0.5*u^2"}
  V_x: {type: Fcn, expr: "0.5*u^2"}
  V_theta: {type: Fcn, expr: "0.5*u^2"}
  fall: {type: Fcn, expr: "abs(u) - pi/2"}
  stop: {type: Stop}
  scope:
    type: Scope
    inputs: [x_d, x, xdot, theta, thetadot, Va, S, s_x, s_theta, V_S, V_x, V_theta]
  x: {type: Outport}
  theta: {type: Outport}
  Va: {type: Outport}
  V_S_out: {type: Outport}
  V_x_out: {type: Outport}
  V_theta_out: {type: Outport}

connections:
  - x_d -> smc.x_d, scope.x_d
  - robot.x -> feedback.x, scope.x, x
  - robot.theta -> feedback.theta, fall, scope.theta, theta
  - robot.xdot -> smc.xdot, scope.xdot
  - robot.thetadot -> smc.thetadot, scope.thetadot
  - feedback.x_m -> smc.x
  - feedback.theta_m -> smc.theta
  - smc.Va -> robot.Va, scope.Va, Va
  - smc.S_out -> scope.S, V_S
  - smc.s_x_out -> scope.s_x, V_x
  - smc.s_theta_out -> scope.s_theta, V_theta
  - V_S -> scope.V_S, V_S_out
  - V_x -> scope.V_x, V_x_out
  - V_theta -> scope.V_theta, V_theta_out
  - fall -> stop
