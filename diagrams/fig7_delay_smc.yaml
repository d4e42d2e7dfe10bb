wiresim: 1
name: fig7_delay_smc
description: >
  Figure 7 of the paper (section 5.2), sliding mode control (aggregated surface, loop_smc.yaml): the fed-back x and theta pass through
  G_D(s) = (-s + 21.46)/(s + 21.46), the first-order Pade approximant of a delay of
  2/21.46 = 0.0932 s (PadeDelay, order 1), 1 m step of x_d at t = 0, from rest upright.
  The paper reports that the SMC copes and the PID-LQR diverges. With this model both fall (the
  unstable pole at 13.1 rad/s leaves a time constant of 0.076 s, shorter than the delay): the
  Stop on |theta| > pi/2 (or, for the SMC, the Stop on its singular input gain) ends the run
  before stop_time. One file per controller so that one robot's fall does not cut the other's
  record short (fig7_delay_smc.yaml, fig7_delay_pid.yaml). --set fb_delay=0.02 shows a delay
  both controllers survive (0.03 s: both fall). --set x_step=0 --set theta0=0.01 (regulation
  from a small tilt, no step) shows the paper's contrast: the SMC stays up, the PID-LQR falls
  at 0.46 s; from theta0 = 0.05, or with any step of 0.1 m or more, the SMC falls too.

parameters:
  fb_delay: 2/21.46   # s
  x_step: 1           # m, step of x_d at t = 0
  theta0: 0           # rad, initial tilt

simulation:
  stop_time: 10
  rel_tol: 1e-6
  abs_tol: 1e-8
  output_interval: 0.01

blocks:
  smc: {type: Subsystem, file: loop_smc.yaml, parameters: {fb_delay: fb_delay, x_step: x_step, theta0: theta0}}
