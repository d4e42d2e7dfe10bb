wiresim: 1
description: >
  A room heated by a thermostat: a Relay with hysteresis switches the heater on when the room
  is 0.5 degrees below the setpoint and off when it is 0.5 degrees above. Time in minutes.
parameters:
  outside: 5       # degC
  setpoint: 20     # degC
  band: 0.5        # degC either side of the setpoint
  tau: 30          # min, the room's thermal time constant (R C)
  heating: 40      # degC, how far above outside the heater alone would take the room
simulation:
  stop_time: 180
  output_interval: 0.5
blocks:
  sp:       {type: Constant, value: setpoint}
  error:    {type: Sum, signs: "+-"}
  heater:   {type: Relay, on_point: band, off_point: -band, on_value: heating, off_value: 0}
  out:      {type: Constant, value: outside}
  drive:    {type: Sum, signs: "++-"}          # outside + heater - T
  rate:     {type: Gain, gain: 1 / tau}
  room:     {type: Integrator, initial: 15}
  scope:    {type: Scope, inputs: [T, heater]}
connections:
  - sp -> error.in1
  - room -> error.in2, drive.in3, scope.T
  - error -> heater
  - heater -> drive.in2, scope.heater
  - out -> drive.in1
  - drive -> rate
  - rate -> room
