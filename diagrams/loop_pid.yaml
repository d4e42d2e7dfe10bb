wiresim: 1
name: loop_pid
description: >
  The closed loop of the experiments (Figures 5-8) with the parallel double-loop PID-LQR
  (pid_lqr_controller.yaml, Figure 4): x_d a step of x_step at step_time, the robot (TWBMR
  block) from rest with tilt theta0, x and theta fed back through feedback_path.yaml (delay
  and noise off by default). A Stop ends the run if |theta| reaches pi/2. Outputs: x, theta,
  Va.

parameters:
  x_step: 1
  step_time: 0
  theta0: 0
  fb_delay: 0
  noise: 0
  seed_x: 1
  seed_theta: 2
  # LQR gains (tools/analysis/pid_lqr.cc; fig4_pid_lqr.yaml says how they were obtained).
  Kpx: -14.34822879
  Kix: -0.1
  Kdx: -29.47769969
  Kp_theta: 1599.989985
  Ki_theta: 0
  Kd_theta: 123.8586368

blocks:
  x_d: {type: Step, time: step_time, before: 0, after: x_step}
  robot: {type: TWBMR, initial: [0, 0, theta0, 0]}
  feedback:
    type: Subsystem
    file: feedback_path.yaml
    parameters: {fb_delay: fb_delay, noise: noise, seed_x: seed_x, seed_theta: seed_theta}
  pid:
    type: Subsystem
    file: pid_lqr_controller.yaml
    parameters: {Kpx: Kpx, Kix: Kix, Kdx: Kdx, Kp_theta: Kp_theta, Ki_theta: Ki_theta,
                 Kd_theta: Kd_theta}
  fall: {type: Fcn, expr: "abs(u) - pi/2"}
  stop: {type: Stop}
  scope: {type: Scope, inputs: [x_d, x, xdot, theta, thetadot, Va]}
  x: {type: Outport}
  theta: {type: Outport}
  Va: {type: Outport}

connections:
  - x_d -> pid.x_d, scope.x_d
  - robot.x -> feedback.x, scope.x, x
  - robot.theta -> feedback.theta, fall, scope.theta, theta
  - robot.xdot -> scope.xdot
  - robot.thetadot -> scope.thetadot
  - feedback.x_m -> pid.x
  - feedback.theta_m -> pid.theta
  - pid.Va -> robot.Va, scope.Va, Va
  - fall -> stop
