wiresim: 1
name: fig8_noise_smc
description: >
  Figure 8 of the paper (section 5.3), sliding mode control (aggregated surface, loop_smc.yaml): uniform noise on [-0.5, 0.5] added to the fed-back
  x and theta (UniformNoise, sample time 0.1 s, Simulink's default, the paper gives none;
  seeds seed_x and seed_theta differ so the channels are independent), 1 m step of x_d at
  t = 0, from rest upright. The paper reports that both stay up, the SMC tracking better. With
  this model noise of +-0.5 rad on the measured tilt is far too much for either controller:
  the robot falls and a Stop ends the run before stop_time (noise of +-0.05 is survived by
  both, +-0.1 by neither; feedback_path.yaml holds the range). One file per controller
  (fig8_noise_smc.yaml, fig8_noise_pid.yaml).

parameters:
  seed_x: 1
  seed_theta: 2
  x_step: 1       # m, step of x_d at t = 0

simulation:
  stop_time: 10
  rel_tol: 1e-6
  abs_tol: 1e-8
  output_interval: 0.01

blocks:
  smc:
    type: Subsystem
    file: loop_smc.yaml
    parameters: {noise: 1, seed_x: seed_x, seed_theta: seed_theta, x_step: x_step}
