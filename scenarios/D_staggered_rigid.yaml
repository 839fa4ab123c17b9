# Scenario D of the reference study: staggered rigid terrain.
id: D
name: Staggered rigid terrain
description: >
  Rigid blocks under alternating wheel lanes (placed on each candidate's own track),
  so left and right wheels climb steps in turn and the rover rolls and pitches.
kind: drive
terrain:
  type: rigid
  friction: 0.8
  relief:
    generator: staggered_steps
    length: 4.5
    width: 2.6
    cell: 0.05
    step_height: 0.06
    step_length: 0.3
    spacing: 0.45
    first_x: 0.9
drive: {speed: 0.2, duration: 8.0}
sim: {time_step: 0.02, solver_iterations: 15, settle_time: 0.5, sample_every: 3}
objectives: [stability, traveled_distance]
