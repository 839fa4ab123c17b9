"""A rover stepped on demand on a scenario's terrain, driven by body-velocity commands.

Unlike :func:`rot_ros.sim.runner.simulate`, which plays a scenario's fixed command to the
end, a :class:`LiveRun` holds its world open and advances it a step at a time, so that a
caller (the drive mode of the sim node) can pace it against the wall clock and change the
command at any time. Steering joints stay straight: the rover turns like a skid-steered
vehicle, each wheel's rim speed being ``v - omega * y`` with ``y`` its lateral position.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rot_ros.rovers import RoverModel
from rot_ros.scenario.model import Scenario, TerrainType
from rot_ros.sim.runner import Recorder
from rot_ros.sim.soft_soil import SoftSoilContact
from rot_ros.sim.trace import Sample
from rot_ros.sim.world import World
from rot_ros.terrain import ComponentsDB
from rot_ros.terramechanics import SoilGrid, get_soil


def skid_steer_wheel_speeds(model: RoverModel, linear: float, angular: float) -> list[float]:
    """Drive joint speeds [rad/s] that move the rover at ``linear`` [m/s], ``angular`` [rad/s].

    Args:
        model: The rover (wheel radii and lateral positions).
        linear: Forward speed of the body [m/s].
        angular: Yaw rate, counter-clockwise seen from above [rad/s].

    Returns:
        One speed per wheel, in the model's wheel order.
    """
    return [(linear - angular * wheel.rest_position[1]) / wheel.radius for wheel in model.wheels]


class LiveRun:
    """One rover design in one scenario's world, advanced step by step.

    The rover starts braked where the scenario puts it. Gravity stays vertical (a tilt
    table scenario is a flat rigid plane here).

    Args:
        scenario: The scenario (terrain, obstacles, soil, physics settings).
        model: The rover.
        components: Terrain components database.
    """

    def __init__(self, scenario: Scenario, model: RoverModel, components: ComponentsDB) -> None:
        self.scenario = scenario
        self.model = model
        self.world = World(scenario, model, components)
        try:
            self.soft = self._soft_contact() if scenario.terrain is TerrainType.DEFORMABLE \
                else None
            self.recorder = Recorder(self.world, self.soft)
        except BaseException:
            self.world.close()
            raise
        self.time_step = scenario.sim.time_step
        self.sample_every = scenario.sim.sample_every
        self.steps = 0

    def _soft_contact(self) -> SoftSoilContact:
        world = self.world
        handles = world.rover
        soil = get_soil(self.scenario.soil or "default")
        return SoftSoilContact(world.client, handles.body, handles.wheel_links,
                               handles.wheel_axes, self.model, soil, world.relief,
                               self.scenario.sim.gravity)

    @property
    def time(self) -> float:
        """Simulated time since the start [s]."""
        return self.steps * self.time_step

    @property
    def grid(self) -> SoilGrid | None:
        """The soil grid with the ruts so far (deformable terrain), else None."""
        return self.soft.grid if self.soft is not None else None

    def command(self, linear: float, angular: float) -> None:
        """Set the body velocity command (kept until the next command).

        Args:
            linear: Forward speed [m/s].
            angular: Yaw rate [rad/s], positive to the left.
        """
        self.drive_wheels(skid_steer_wheel_speeds(self.model, linear, angular))

    def drive_wheels(self, speeds: Sequence[float]) -> None:
        """Command each drive joint's speed [rad/s] (clipped to the motor limit)."""
        if len(speeds) != len(self.model.wheels):
            raise ValueError(f"{len(speeds)} wheel speeds for {len(self.model.wheels)} wheels")
        if not np.all(np.isfinite(speeds)):
            raise ValueError(f"wheel speeds must be finite, got {list(speeds)}")
        self.world.drive_wheels(list(speeds))

    def step(self) -> Sample | None:
        """Advance one physics step.

        Returns:
            A sample every ``sample_every`` steps (the scenario's sampling), else None.

        Raises:
            SimulationDiverged: The state exploded.
            BoggedDownError: A wheel sank deeper than its radius.
        """
        if self.soft is not None:
            self.soft.apply()
        self.world.client.stepSimulation()
        self.steps += 1
        if self.steps % self.sample_every:
            return None
        return self.recorder.sample(self.time)

    def sample(self) -> Sample:
        """The current state."""
        return self.recorder.sample(self.time)

    def close(self) -> None:
        """Release the physics client."""
        self.world.close()
