# Scenario C of the reference study: no obstacle in soft soil.
id: C
name: No obstacle in soft soil
description: >
  Drive straight ahead on flat deformable soil. Measures the motion resistance of the
  wheels (power) and the depth of the tracks, the following wheels running in the ruts.
kind: drive
terrain:
  type: deformable
  soil: default
  relief: {generator: flat, length: 4.5, width: 2.6, cell: 0.05}
drive: {speed: 0.15, duration: 10.0}
# No rigid contact here (the soil forces are applied, not solved): 10 solver iterations
# give the same result as 15 for the joints' motors.
sim: {time_step: 0.02, solver_iterations: 10, settle_time: 1.0, sample_every: 5}
objectives: [average_power, accumulated_sinkage]
