wiresim: 1
description: The TWBMR plant alone, upright, for `wiresim linearize` (input Va, outputs x, theta).
blocks:
  Va: {type: Inport, width: 1}
  plant: {type: TWBMR}
  x: {type: Outport}
  theta: {type: Outport}
connections:
  - Va -> plant.Va
  - plant.x -> x
  - plant.theta -> theta
