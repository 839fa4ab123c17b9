# Reference study of the MER/MSL-type rocker-bogie rover, on the same scenarios and
# objectives as the ExoMars study (scenarios/studies/exomars.yaml) so that the two
# concepts can be compared (trade-off between suspension concepts).
name: rocker_bogie_reference
description: >
  Rocker-bogie with a differential (a rocker per side carrying the front wheel and a
  bogie with the middle and rear wheels) optimized on the reference scenarios A-G.
rover: rocker_bogie

# Search ranges [m]; the nominal values are the concept's.
parameters:
  rocker_front_length: {low: 0.55, high: 0.85}
  rocker_rear_length: {low: 0.26, high: 0.44}
  bogie_length: {low: 0.45, high: 0.75}
  rocker_pivot_height: {low: 0.26, high: 0.40}
  wheel_radius: {low: 0.09, high: 0.16}
  wheel_width: {low: 0.07, high: 0.13}
  vehicle_track: {low: 0.80, high: 1.20}
  suspension_to_box_cm: {low: 0.22, high: 0.38}

# Objectives per scenario: Table 1 of the reference (the defaults, written out here).
scenarios:
  - {id: A, objectives: [overall_mass, average_power, accumulated_sinkage]}
  - {id: B, objectives: [average_power, accumulated_sinkage]}
  - {id: C, objectives: [average_power, accumulated_sinkage]}
  - {id: D, objectives: [stability, traveled_distance]}
  - {id: E, objectives: [stability, traveled_distance]}
  - {id: F, objectives: [stability]}
  - {id: G, objectives: [stability, attitude_path]}

constraints:
  min_ground_clearance_m: 0.20
  max_stowed_length_m: 2.0
  max_stowed_width_m: 1.3
  steepest_slope_deg: 30.0

algorithm:
  name: nsga2
  options: {crossover_prob: 0.9, crossover_eta: 15, mutation_eta: 20}
population: 32
generations: 12
seed: 1
objective_aggregation: pareto
