wiresim: 1
name: fig5_nominal
description: >
  Figure 5 of the paper: the nominal closed loop, sliding mode control against PID-LQR, side
  by side in one diagram (two robots, loop_smc.yaml and loop_pid.yaml). Both start at rest
  upright; x_d steps by 1 m at t = 0. The SMC is the aggregated-surface controller
  (smc_controller.yaml; the paper's own summed laws diverge, smc_paper_surfaces.yaml); the
  PID-LQR gains are the LQR design of fig4_pid_lqr.yaml (Table 1's do not stabilize).
  The scope `compare` holds x, xdot, theta, thetadot and Va of both; smc.scope.csv and
  pid.scope.csv hold each loop's full record. A fall of either robot would end the run.

parameters:
  x_step: 1
  step_time: 0

simulation:
  stop_time: 10
  rel_tol: 1e-6
  abs_tol: 1e-8
  output_interval: 0.01

blocks:
  smc: {type: Subsystem, file: loop_smc.yaml, parameters: {x_step: x_step, step_time: step_time}}
  pid: {type: Subsystem, file: loop_pid.yaml, parameters: {x_step: x_step, step_time: step_time}}
  compare: {type: Scope, inputs: [x_smc, theta_smc, Va_smc, x_pid, theta_pid, Va_pid]}

connections:
  - smc.x -> compare.x_smc
  - smc.theta -> compare.theta_smc
  - smc.Va -> compare.Va_smc
  - pid.x -> compare.x_pid
  - pid.theta -> compare.theta_pid
  - pid.Va -> compare.Va_pid
