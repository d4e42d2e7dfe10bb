wiresim: 1
name: feedback_path
description: >
  What the controller sees of x and theta in the paper's experiments (section 5): the
  measurement, optionally delayed by G_D(s) = (-s + 21.46)/(s + 21.46) (section 5.2: the
  first-order Pade approximant of a delay of 2/21.46 = 0.0932 s) and optionally with uniform
  noise on [-0.5, 0.5] added (section 5.3). fb_delay = 0 makes the PadeDelay blocks a
  pass-through; noise = 0 multiplies the noise by zero. The paper does not give the noise's
  sample time: 0.1 s is Simulink's default. The two channels have different seeds so their
  noise is independent. Inputs x, theta; outputs x_m, theta_m.

parameters:
  fb_delay: 0           # s; 2/21.46 for G_D
  noise: 0              # 1 adds the noise
  noise_min: -0.5
  noise_max: 0.5
  noise_sample_time: 0.1
  seed_x: 1
  seed_theta: 2

blocks:
  x: {type: Inport, width: 1}
  theta: {type: Inport, width: 1}
  delay_x: {type: PadeDelay, delay: fb_delay, order: 1}
  delay_theta: {type: PadeDelay, delay: fb_delay, order: 1}
  noise_x: {type: UniformNoise, minimum: noise_min, maximum: noise_max, seed: seed_x,
            sample_time: noise_sample_time}
  noise_theta: {type: UniformNoise, minimum: noise_min, maximum: noise_max, seed: seed_theta,
                sample_time: noise_sample_time}
  gain_x: {type: Gain, gain: noise}
  gain_theta: {type: Gain, gain: noise}
  sum_x: {type: Sum, signs: "++"}
  sum_theta: {type: Sum, signs: "++"}
  x_m: {type: Outport}
  theta_m: {type: Outport}

connections:
  - x -> delay_x
  - theta -> delay_theta
  - noise_x -> gain_x
  - noise_theta -> gain_theta
  - delay_x -> sum_x.in1
  - gain_x -> sum_x.in2
  - delay_theta -> sum_theta.in1
  - gain_theta -> sum_theta.in2
  - sum_x -> x_m
  - sum_theta -> theta_m
