wiresim_sweep: 1
diagram: ../loop_pid.yaml
description: >
  The throughput Monte Carlo of docs/sweeps.md ("Measured"): the o1-style loop (TWBMR and the
  two PIDs of the PID-LQR, 5 s, rel_tol 1e-6) from a drawn initial tilt and a drawn body mass,
  10,000 runs. With runs: 100000 it is the flat-memory measurement.
simulation: {stop_time: 5, rel_tol: 1e-6}
random:
  runs: 10000
  seed: 1
  draw:
    theta0: {normal: [0, 0.01]}
    robot.Mp: {uniform: [0.9, 1.36]}
metrics:
  x_end: final(scope.x)
  theta_peak: max_abs(scope.theta)
