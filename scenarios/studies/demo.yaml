# A small study that runs in a few minutes: the ExoMars-type rover, four parameters,
# the seven scenarios A-G with the objectives of Table 1 (the defaults), NSGA-II with
# 8 designs over 2 generations after the nominal one: 17 designs x 7 scenarios.
name: demo
description: Quick ExoMars study over the reference scenarios A-G.
rover: exomars

parameters:
  wheel_radius: {low: 0.10, high: 0.15}
  wheel_width: {low: 0.08, high: 0.12}
  vehicle_track: {low: 0.85, high: 1.15}
  rear_to_front_bogie: {low: 0.95, high: 1.20}

scenarios: [A, B, C, D, E, F, G]

algorithm: nsga2
population: 8
generations: 2
seed: 1
