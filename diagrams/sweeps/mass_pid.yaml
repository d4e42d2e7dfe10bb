wiresim_sweep: 1
diagram: ../loop_pid.yaml
description: >
  Body mass off nominal, -50 % to +80 %, in the plant only (robot.Mp; the controller stays
  designed for 1.13 kg): the nominal 1 m step, 20 s. docs/reproduction.md quotes the summary.
simulation: {stop_time: 20, rel_tol: 1e-6, abs_tol: 1e-8}
grid:
  robot.Mp: [0.565, 0.678, 0.904, 1.017, 1.13, 1.243, 1.356, 1.582, 1.808, 2.034]
metrics:
  settle: settling_time(scope.x, 1, 0.02)
  x_max: max(scope.x)
  x_min: min(scope.x)
  theta_peak: max_abs(scope.theta)
  va_peak: max_abs(scope.Va)
  x_end: final(scope.x)
