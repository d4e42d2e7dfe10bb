wiresim: 1
name: fig4_pid_lqr_table1
description: >
  Figure 4's loop (fig4_pid_lqr.yaml, used whole as a Subsystem) with the paper's Table 1
  PID-LQR gains. They do not stabilize the robot: the linear closed loop has a pole at +11.24
  (twbmr-model.md); the step of x_d at t = 1 s tips the robot over and the Stop on
  |theta| > pi/2 ends the run at about t = 1.17 s. The same as
    wiresim run diagrams/fig4_pid_lqr.yaml --set Kpx=300 --set Kix=50 --set Kdx=20
      --set Kp_theta=85.1 --set Ki_theta=30.25 --set Kd_theta=10.17
  except that the CSV is loop.scope.csv.

simulation:
  stop_time: 10

blocks:
  loop:
    type: Subsystem
    file: fig4_pid_lqr.yaml
    parameters: {Kpx: 300, Kix: 50, Kdx: 20, Kp_theta: 85.1, Ki_theta: 30.25, Kd_theta: 10.17}
