wiresim: 1
name: twbmr_fig1_closed_loop
description: >
  Test (tests/twbmr_test.cc): two closed loops with the PID-LQR controller
  (diagrams/pid_lqr_controller.yaml), one around the TWBMR block, one around the
  elementary-block plant of Figure 1 (diagrams/fig1_twbmr_plant.yaml), same reference (a 1 m
  step of x_d at t = 0.5) and the same disturbance force (a 0.5 N pulse at height Z from t = 3
  to 3.5, which F's default of 0 would otherwise skip). Tight tolerances.

parameters:
  Z: 0.1

simulation:
  stop_time: 6
  rel_tol: 1e-12
  abs_tol: 1e-14
  output_interval: 0.01

blocks:
  x_d: {type: Step, time: 0.5, after: 1}
  F_on: {type: Step, time: 3, after: 0.5}
  F_off: {type: Step, time: 3.5, after: 0.5}
  F: {type: Sum, signs: "+-"}
  block: {type: TWBMR, Z: Z, initial: [0, 0, 0.02, 0]}
  fig1:
    type: Subsystem
    file: ../../diagrams/fig1_twbmr_plant.yaml
    parameters: {Z: Z, theta0: 0.02}
  pid_b: {type: Subsystem, file: ../../diagrams/pid_lqr_controller.yaml}
  pid_f: {type: Subsystem, file: ../../diagrams/pid_lqr_controller.yaml}
  scope:
    type: Scope
    inputs: [x_b, xdot_b, theta_b, thetadot_b, Va_b, x_f, xdot_f, theta_f, thetadot_f, Va_f]

connections:
  - x_d -> pid_b.x_d, pid_f.x_d
  - F_on -> F.in1
  - F_off -> F.in2
  - F -> block.F, fig1.F
  - block.x -> pid_b.x, scope.x_b
  - block.theta -> pid_b.theta, scope.theta_b
  - block.xdot -> scope.xdot_b
  - block.thetadot -> scope.thetadot_b
  - pid_b.Va -> block.Va, scope.Va_b
  - fig1.x -> pid_f.x, scope.x_f
  - fig1.theta -> pid_f.theta, scope.theta_f
  - fig1.xdot -> scope.xdot_f
  - fig1.thetadot -> scope.thetadot_f
  - pid_f.Va -> fig1.Va, scope.Va_f
