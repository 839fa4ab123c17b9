# Scenario B of the reference study: two obstacles in soft soil.
id: B
name: Two obstacles in soft soil
description: >
  As A, with a rock in the track of the left front wheel and a later one in the track
  of the right front wheel, so the rover rolls one way, then the other.
kind: drive
terrain:
  type: deformable
  soil: default
  friction: 0.7
  relief: {generator: flat, length: 5.0, width: 2.6, cell: 0.05}
obstacles:
  - rock: {height: 0.08, seed: 11, width: 0.25}
    wheel: front_left
    ahead: 0.35
    embed: 0.01
  - rock: {height: 0.08, seed: 23, width: 0.25}
    wheel: front_right
    ahead: 0.85
    embed: 0.01
drive: {speed: 0.15, duration: 10.0}
sim: {time_step: 0.02, solver_iterations: 15, settle_time: 1.0, sample_every: 3}
objectives: [average_power, accumulated_sinkage]
