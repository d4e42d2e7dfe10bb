wiresim: 1
name: twbmr_pid_loop
description: >
  The benchmark loop: the TWBMR under the parallel double-loop PID-LQR of
  diagrams/pid_lqr_controller.yaml (the same gains and filter), flat, from rest upright with a
  1 m step of x_d at t = 0, 5 s. bench/hand_loops.cc writes the same loop by hand on CVODE.
  Va = -D_x(s) (x - x_d) - D_a(s) theta, D(s) = Kp + Ki/s + Kd N s/(s + N).

simulation: {stop_time: 5, output_interval: 0.01, rel_tol: 1e-6, abs_tol: 1e-8}

blocks:
  x_d: {type: Step, time: 0, before: 0, after: 1}
  robot: {type: TWBMR, initial: [0, 0, 0, 0]}
  e_x: {type: Sum, signs: "+-"}
  D_x: {type: PID, P: -14.34822879, I: -0.1, D: -29.47769969, N: 100}
  D_a: {type: PID, P: 1599.989985, I: 0, D: 123.8586368, N: 100}
  u: {type: Sum, signs: "--"}
  scope: {type: Scope, inputs: [x, theta, Va]}

connections:
  - x_d -> e_x.in2
  - robot.x -> e_x.in1, scope.x
  - robot.theta -> D_a, scope.theta
  - e_x -> D_x
  - D_x -> u.in1
  - D_a -> u.in2
  - u -> robot.Va, scope.Va
