wiresim: 1
name: discrete_pid
description: >
  A sampled control loop: a DiscretePID (T = 0.1 s) closes the loop around the continuous
  plant 1/(s + 1) through a sampler (ZeroOrderHold on the measurement, the A/D converter);
  the PID's output is held between hits (the D/A converter). The reference steps from 0 to 1
  at t = 0.25, between two hits, so the loop first sees it at t = 0.3.

  Sampled at the hits, the loop is exactly the difference equations
    e_k = r(kT) - y_k,  d_k = N (e_k - f_k),  u_k = P e_k + I xi_k + D d_k,
    xi_{k+1} = xi_k + T e_k,  f_{k+1} = f_k + T d_k,
    y_{k+1} = exp(-T) y_k + (1 - exp(-T)) u_k      (1/(s + 1) under a held input),
  which tests/discrete_pid_example_test.cc compares with the run. The integral term removes the offset a
  proportional controller would leave on this type-0 plant: y settles at the reference
  (within 2 % from t = 2.2 s on; peak 1.007, 1.0028 at 5 s).

parameters:
  T: 0.1          # s, sample time of the sampler and the PID
  P: 2
  I: 2            # 1/s
  D: 0.2          # s
  N: 5            # rad/s: the forward-Euler filter's pole, 1 - N*T, must lie in (-1, 1)
  r: 1            # the reference after the step

simulation:
  stop_time: 5
  output_interval: 0.05

blocks:
  ref: {type: Step, time: 0.25, before: 0, after: r}
  error: {type: Sum, signs: "+-"}
  pid: {type: DiscretePID, P: P, I: I, D: D, N: N, sample_time: T}
  plant: {type: TransferFcn, num: [1], den: [1, 1]}
  sampler: {type: ZeroOrderHold, sample_time: T}
  scope: {type: Scope, inputs: [r, u, y, y_sampled]}

connections:
  - ref -> error.in1, scope.r
  - sampler -> error.in2, scope.y_sampled
  - error -> pid
  - pid -> plant, scope.u
  - plant -> sampler, scope.y
