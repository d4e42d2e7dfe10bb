wiresim_sweep: 1
diagram: ../loop_pid.yaml
description: >
  The largest feedback delay the PID-LQR loop tolerates with the nominal 1 m step of x_d at t = 0,
  from rest upright:
  the fed-back x and theta delayed by fb_delay, 0 to 150 ms every 0.5 ms, through the paper's
  first-order Pade approximant G_D (feedback_path.yaml) or the exact transport delay
  (feedback_path_transport.yaml). A run tolerates its delay when its status is ok (it reached
  20 s: no fall, no singular-gain Stop) and x_settled and theta_settled are at most 18 (over
  the last 2 s |x - x_d| <= 5 cm and |theta| <= 0.05 rad); the largest tolerated delay is the
  last tolerated fb_delay before the first one that is not, for each feedback.file
  (docs/sweeps.md, "The largest tolerated delay"; tools/sweeps/delay_limits.py prints it).
simulation: {stop_time: 20, rel_tol: 1e-6, abs_tol: 1e-8}
set:
  x_step: 1          # the nominal 1 m step of x_d at t = 0, from rest upright
  theta0: 0
grid:
  feedback.file: [feedback_path.yaml, feedback_path_transport.yaml]
  fb_delay: {from: 0, to: 0.15, count: 301}
metrics:
  x_settled: settling_time(scope.x, x_step, 0.05)   # 5 cm band (absolute when x_step is 0)
  theta_settled: settling_time(scope.theta, 0, 0.05)
  theta_peak: max_abs(scope.theta)
  va_peak: max_abs(scope.Va)
  x_end: final(scope.x)
