# Scenario D's staggered steps with a coarse, under-iterated solver under heavy gravity:
# many designs explode or fall through the ground, the simulator must report them
# "diverged" (the test fails with a clear message if none or all of its designs diverge).
id: U
name: Unstable staggered steps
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
sim: {time_step: 0.05, solver_iterations: 1, settle_time: 0.0, gravity: 20.0, sample_every: 1}
objectives: [stability, traveled_distance]
