"""Terramechanics contact for soft soil, applied to the wheel bodies every physics step.

There is no collision body for deformable ground: each step the wheel states are read
from PyBullet, the Bekker-Wong/Janosi/Ishigami forces of all wheels are computed at once
(:class:`~rot_ros.terramechanics.WheelSoilContact`), and applied as external force and
torque at the wheel centres. The soil grid keeps the ruts, so following wheels run in
the tracks of the leading ones.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rot_ros.bullet import pybullet
from rot_ros.errors import RotError
from rot_ros.rovers import RoverModel
from rot_ros.sim.kinematics import cross_rows, normalize_rows, rotate
from rot_ros.terrain import Relief
from rot_ros.terramechanics import Soil, SoilGrid, WheelSoilContact, solve_steady_state

# Below this speed [m/s] slip is measured against it, so a wheel at rest has no slip
# singularity (and the velocity-dependent shear force stays stable at the time step).
SLIP_SPEED_FLOOR = 0.05
# Damping ratio of the wheel's vertical motion on the soil's pressure-sinkage stiffness.
DAMPING_RATIO = 0.7
# Soil grid cell [m], and steps between two updates of the ruts (the wheels move less
# than a cell meanwhile; each update imprints a footprint long enough to leave no gap).
GRID_CELL = 0.02
GRID_UPDATE_STEPS = 5


class BoggedDownError(RotError):
    """A wheel sank deeper than its radius: the rover is stuck."""


@dataclass
class SoilState:
    """What the soil did to each wheel in the last step (arrays of shape (n_wheels,)).

    Attributes:
        sinkage: Depth of the wheel's lowest point below the undisturbed surface [m].
        slip: Longitudinal slip.
        slip_angle: Lateral slip angle [rad].
        normal_force: Normal force, damping included [N].
        drawbar_pull: Force along the heading [N].
        lateral_force: Force along the axle [N].
        resisting_torque: Soil moment against the spin [N m].
    """

    sinkage: np.ndarray
    slip: np.ndarray
    slip_angle: np.ndarray
    normal_force: np.ndarray
    drawbar_pull: np.ndarray
    lateral_force: np.ndarray
    resisting_torque: np.ndarray


class SoftSoilContact:
    """Wheel-soil forces of one rover on a deformable relief.

    Args:
        client: The physics client.
        body: Rover body id.
        wheel_links: Link index of each wheel.
        wheel_axes: (n, 3) drive axis of each wheel in its link frame.
        model: The rover (wheel sizes, mass).
        soil: Soil under every wheel.
        relief: Undisturbed soil surface.
        gravity: Magnitude of gravity [m/s^2].
    """

    def __init__(self, client, body: int, wheel_links: list[int], wheel_axes: np.ndarray,
                 model: RoverModel, soil: Soil, relief: Relief, gravity: float) -> None:
        self.client = client
        self.body = body
        self.links = list(wheel_links)
        self.local_axes = np.asarray(wheel_axes, dtype=float)
        self.names = [w.name for w in model.wheels]
        self.radius = np.array([w.radius for w in model.wheels])
        self.width = np.array([w.width for w in model.wheels])
        self.relief = relief
        self.flat = float(np.ptp(relief.heights)) == 0.0
        self.contact = WheelSoilContact(soil, self.radius, self.width, gravity=gravity)
        xmin, xmax, ymin, ymax = relief.extent
        shape = (int(np.ceil((ymax - ymin) / GRID_CELL)) + 1,
                 int(np.ceil((xmax - xmin) / GRID_CELL)) + 1)
        self.grid = SoilGrid((xmin, ymin), GRID_CELL, shape)
        self.damping = self._damping(model, soil, gravity)
        n = len(self.links)
        self.state = SoilState(*(np.zeros(n) for _ in range(7)))
        self.client_id = client._client
        self.surface_height = np.full(n, float(relief.heights.flat[0]))
        self.up = np.tile([0.0, 0.0, 1.0], (n, 1))
        self.rut = np.zeros(n)
        self.steps = -1

    def _damping(self, model: RoverModel, soil: Soil, gravity: float) -> np.ndarray:
        """Vertical damping [N s/m] from the soil stiffness at the static load."""
        n = len(model.wheels)
        load = model.mass_kg * gravity / n
        mass = model.mass_kg / n
        coefficients = []
        for radius, width in zip(self.radius, self.width, strict=True):
            low = solve_steady_state(soil, radius, width, 0.9 * load, 0.0).sinkage_m
            high = solve_steady_state(soil, radius, width, 1.1 * load, 0.0).sinkage_m
            stiffness = 0.2 * load / max(high - low, 1e-9)
            coefficients.append(2.0 * DAMPING_RATIO * np.sqrt(stiffness * mass))
        return np.array(coefficients)

    def apply(self) -> SoilState:
        """Compute the soil forces of this step, apply them and update the ruts.

        Returns:
            The soil state of every wheel.

        Raises:
            BoggedDownError: A wheel sank deeper than its radius.
        """
        # Raw pybullet calls with the client id: the BulletClient wrapper costs per call.
        cid = self.client_id
        states = pybullet.getLinkStates(self.body, self.links, computeLinkVelocity=1,
                                        physicsClientId=cid)
        # URDF link frame (the wheel centre) and the velocities of the wheel's centre of mass
        rows = np.array([s[4] + s[5] + s[6] + s[7] for s in states])
        centre, velocity, spin = rows[:, :3], rows[:, 7:10], rows[:, 10:]
        axle = rotate(rows[:, 3:7], self.local_axes)
        if self.flat:
            surface = self.surface_height
            normal = self.up
            # heading = axle x up; down = in-plane unit vector towards the ground
            heading = normalize_rows(np.column_stack((axle[:, 1], -axle[:, 0],
                                                      np.zeros(len(axle)))))
            down = normalize_rows(axle[:, 2:3] * axle - normal)
        else:
            surface = self.relief.height_at(centre[:, 0], centre[:, 1])
            normal = self.relief.normal_at(centre[:, 0], centre[:, 1])
            heading = normalize_rows(cross_rows(axle, normal))
            down = normalize_rows(np.sum(normal * axle, axis=1, keepdims=True) * axle - normal)
        sinkage = surface - (centre[:, 2] + self.radius * down[:, 2])
        if np.any(sinkage > self.radius):
            deep = self.names[int(np.argmax(sinkage - self.radius))]
            raise BoggedDownError(f"wheel {deep} sank deeper than its radius (bogged down)")

        forward = np.einsum("ij,ij->i", velocity, heading)
        lateral = np.einsum("ij,ij->i", velocity, axle)
        vertical = np.einsum("ij,ij->i", velocity, normal)
        rim = self.radius * np.einsum("ij,ij->i", spin, axle)
        direction = np.where(np.abs(rim) >= np.abs(forward), np.sign(rim), np.sign(forward))
        direction[direction == 0.0] = 1.0
        reference = np.maximum(np.maximum(np.abs(rim), np.abs(forward)), SLIP_SPEED_FLOOR)
        slip = np.clip(direction * (rim - forward) / reference, -0.95, 0.95)
        slip_angle = np.arctan2(lateral, np.maximum(np.abs(forward), SLIP_SPEED_FLOOR))

        self.steps += 1
        update_grid = self.steps % GRID_UPDATE_STEPS == 0
        if update_grid:
            # the soil a wheel meets lies ahead of its centre
            ahead = centre + (direction * 0.5 * self.radius)[:, None] * heading
            self.rut = self.grid.rut_depth_at(ahead[:, 0], ahead[:, 1])
        forces = self.contact.forces(sinkage, slip, slip_angle, self.rut)
        in_soil = sinkage > 0.0
        normal_force = np.where(
            in_soil, np.maximum(forces.normal_force - self.damping * vertical, 0.0), 0.0)
        drawbar_pull = direction * forces.drawbar_pull
        total = (normal_force[:, None] * normal + drawbar_pull[:, None] * heading
                 + forces.lateral_force[:, None] * axle)
        torque = -(direction * forces.resisting_torque)[:, None] * axle
        total_rows = total.tolist()
        torque_rows = torque.tolist()
        centre_rows = centre.tolist()
        for i, link in enumerate(self.links):
            if in_soil[i]:
                pybullet.applyExternalForce(self.body, link, total_rows[i], centre_rows[i],
                                            pybullet.WORLD_FRAME, physicsClientId=cid)
                pybullet.applyExternalTorque(self.body, link, torque_rows[i],
                                             pybullet.WORLD_FRAME, physicsClientId=cid)

        if update_grid and np.any(in_soil):
            # the rut it leaves lies behind
            behind = centre - (direction * GRID_UPDATE_STEPS * GRID_CELL / 2.0)[:, None] * heading
            depth = np.where(in_soil, self.contact.plastic_depth(sinkage, self.rut), 0.0)
            self.grid.imprint(behind[:, 0], behind[:, 1],
                              np.arctan2(heading[:, 1], heading[:, 0]), self.width,
                              (GRID_UPDATE_STEPS + 1) * GRID_CELL, depth)

        state = self.state
        state.sinkage = np.maximum(sinkage, 0.0)
        state.slip = slip
        state.slip_angle = slip_angle
        state.normal_force = normal_force
        state.drawbar_pull = drawbar_pull
        state.lateral_force = forces.lateral_force
        state.resisting_torque = forces.resisting_torque
        return state
