wiresim_sweep: 1
diagram: ../loop_pid.yaml
description: >
  Monte Carlo of the noise claim: uniform measurement noise on [-noise, noise] on the fed-back
  x and theta (feedback_path.yaml's UniformNoise on [-1, 1], sample time 0.1 s, times noise), 100 seed pairs at each amplitude from 0.05 to 0.5; the
  fall probability at an amplitude is the share of its runs with status stopped (|theta|
  reached pi/2). The nominal 1 m step, 20 s.
simulation: {stop_time: 20, rel_tol: 1e-6, abs_tol: 1e-8}
set:
  feedback.noise_min: -1
  feedback.noise_max: 1
grid:
  noise: {from: 0.05, to: 0.5, count: 10}
random:
  runs: 100
  seed: 2020
  draw:
    seed_x: {integer: [0, 1000000000]}
    seed_theta: {integer: [0, 1000000000]}
metrics:
  theta_peak: max_abs(scope.theta)
  x_end: final(scope.x)
  va_rms: rms(scope.Va)
