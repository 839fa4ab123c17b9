# Scenario E of the reference study: undulating rigid terrain.
id: E
name: Undulating rigid terrain
description: >
  Rigid ground with sinusoidal undulations, varying across the track too, so that the
  suspension works in pitch and roll.
kind: drive
terrain:
  type: rigid
  friction: 0.8
  relief:
    generator: undulating
    length: 4.5
    width: 2.6
    cell: 0.1
    amplitude: 0.04
    wavelength: 1.1
    lateral_wavelength: 2.4
drive: {speed: 0.2, duration: 8.0}
sim: {time_step: 0.02, solver_iterations: 15, settle_time: 0.5, sample_every: 3}
objectives: [stability, traveled_distance]
