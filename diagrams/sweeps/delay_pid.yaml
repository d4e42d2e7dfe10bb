wiresim_sweep: 1
diagram: ../loop_pid.yaml
description: >
  The largest feedback delay the PID-LQR loop survives: the fed-back x and theta
  delayed by fb_delay (0 to 150 ms in 5 ms steps) through the Pade delay (feedback_path.yaml,
  the paper's G_D) or the exact transport delay (feedback_path_transport.yaml), with the 1 m
  step (x_step 1, theta0 0) and in regulation (x_step 0, theta0 0.01 rad). A fall
  (|theta| = pi/2) ends a run with status stopped. Replaces tools/sweeps/delay_sweep.sh.
simulation: {stop_time: 20, rel_tol: 1e-6, abs_tol: 1e-8}
grid:
  feedback.file: [feedback_path.yaml, feedback_path_transport.yaml]
  x_step: [1, 0]
  theta0: [0, 0.01]
  fb_delay: {from: 0, to: 0.15, count: 31}
metrics:
  x_end: final(scope.x)
  theta_end: final(scope.theta)
  theta_peak: max_abs(scope.theta)
  va_peak: max_abs(scope.Va)
  x_error_iae: integral_abs(scope.x)
