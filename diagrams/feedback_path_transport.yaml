wiresim: 1
name: feedback_path_transport
description: >
  feedback_path.yaml with the true transport delay instead of its Pade approximant: the
  measured x and theta are x(t - fb_delay) and theta(t - fb_delay) (TransportDelay; 0 before
  t = fb_delay, which for a robot starting at rest upright is its own initial state), plus the
  same optional uniform noise. Same parameters, inputs and outputs as feedback_path.yaml, so
  either loop takes it in place of that file without other changes:
    wiresim run diagrams/loop_smc.yaml --set feedback.file=feedback_path_transport.yaml
  (the file name resolves against the loop's directory). Used by diagrams/sweeps/delay_*.yaml.

parameters:
  fb_delay: 0           # s; 0 is a pass-through
  noise: 0              # 1 adds the noise
  noise_min: -0.5
  noise_max: 0.5
  noise_sample_time: 0.1
  seed_x: 1
  seed_theta: 2

blocks:
  x: {type: Inport, width: 1}
  theta: {type: Inport, width: 1}
  delay_x: {type: TransportDelay, delay: fb_delay}
  delay_theta: {type: TransportDelay, delay: fb_delay}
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
