# Reference study of the ExoMars-type triple-bogie rover: the seven design parameters of
# Table 3 of the reference, varied around their nominal values, in the seven scenarios A-G
# with the objectives of Table 1 (14 objectives, each normalised by the nominal design).
# Run it with rot_ros.optimize.run_study, or distributed over ROS 2 (one sim node per
# scenario); the nominal design is evaluated first.
name: exomars_reference
description: >
  ExoMars-type triple bogie (two side bogies pivoting in pitch, a transverse rear bogie
  pivoting in roll) optimized on the reference scenarios A-G.
rover: exomars

# Search ranges [m]; the nominal values are the concept's (Table 3 of the reference).
parameters:
  rear_to_front_bogie: {low: 0.85, high: 1.30}
  front_bogie_length: {low: 0.48, high: 0.80}
  wheel_width: {low: 0.07, high: 0.13}
  wheel_radius: {low: 0.09, high: 0.16}
  wheel_axis_to_bogie: {low: 0.16, high: 0.26}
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

# Requirements that keep solutions buildable (rot_ros.rovers.Constraints).
constraints:
  min_ground_clearance_m: 0.20
  max_stowed_length_m: 2.0
  max_stowed_width_m: 1.3
  steepest_slope_deg: 30.0

# With 14 objectives, nsga3 (reference directions) is the many-objective alternative.
algorithm:
  name: nsga2
  options: {crossover_prob: 0.9, crossover_eta: 15, mutation_eta: 20}
population: 32
generations: 12
seed: 1
objective_aggregation: pareto
