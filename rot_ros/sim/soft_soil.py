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
from rot_ros.sim.kinematics import axis_rotation_map, cross_rows, normalize_rows, rotate_axes
from rot_ros.terrain import Relief
from rot_ros.terramechanics import Soil, SoilGrid, WheelSoilContact

# Below this speed [m/s] slip is measured against it, so a wheel at rest has no slip
# singularity. Below it too, the soil's tangential forces and moment (those of a rolling
# wheel: the stresses ahead of it make the compaction resistance) fade in proportion to
# the speed, their "engagement", relaxed like the slip: a wheel at rest on flat soil feels
# none, where otherwise the rolling resistance of a wheel that does not roll would push
# a braked rover about while it settles into the soil.
SLIP_SPEED_FLOOR = 0.05
# Rolling speed [m/s] (rim plus centre) a wheel must exceed against its last sense of
# rolling to reverse it.
ROLLING_SPEED_HYSTERESIS = 1e-3
# Distance [m] a wheel rolls while its slip and slip angle settle to new values (the
# relaxation length of tyre models): the soil's shear builds up over the contact patch,
# not at once, and an instantaneous slip would make the tangential forces a stiff
# velocity feedback that explodes at the physics time step.
RELAXATION_LENGTH = 0.05
# Damping ratio of the wheel's vertical motion on the soil's pressure-sinkage stiffness.
DAMPING_RATIO = 0.7
# Sinkage [m] over which that damping comes in: a wheel that touches the soil by a
# hair's breadth must not meet the full damping force of its falling speed (the outcome
# of a run would jump between designs whose wheels start a hair above or below the soil).
DAMPING_ONSET = 0.002
# Soil grid cell [m], and simulated time [s] between two imprints of the ruts; each
# imprints the stretch each wheel's lowest point covered since the last one. (The ruts
# ahead of the wheels are read every step: read at this period, their steps made the
# objectives of neighbouring designs scatter by 10 % and more.)
GRID_CELL = 0.02
GRID_UPDATE_PERIOD = 0.2

# numpy constants of the step: arithmetic with a 0-d array is cheaper than with a float.
_ONE = np.array(1.0)
_ZERO = np.array(0.0)
_SLIP_SPEED_FLOOR = np.array(SLIP_SPEED_FLOOR)
_INVERSE_SLIP_SPEED_FLOOR = np.array(1.0 / SLIP_SPEED_FLOOR)
_ROLLING_SPEED_HYSTERESIS = np.array(ROLLING_SPEED_HYSTERESIS)
_MAX_SLIP = np.array(0.95)
_MIN_SLIP = np.array(-0.95)
_MIN_DEPTH = np.array(1e-3)  # [m] below which the tangent stiffness is not taken
_MIN_HORIZONTAL = np.array(1e-12)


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
        force: (n_wheels, 3) total soil force on each wheel, world frame [N].
    """

    sinkage: np.ndarray
    slip: np.ndarray
    slip_angle: np.ndarray
    normal_force: np.ndarray
    drawbar_pull: np.ndarray
    lateral_force: np.ndarray
    resisting_torque: np.ndarray
    force: np.ndarray


class SoftSoilContact:
    """Wheel-soil forces of one rover on a deformable relief.

    The forces are explicit in the wheel states of the step, so the two fast modes they
    act on are treated so as to stay stable at the scenarios' time steps: the slip and
    slip angle relax towards their kinematic values over :data:`RELAXATION_LENGTH`
    (steady-state forces are unchanged), and the vertical damping is taken implicitly on
    each wheel's effective vertical mass, from the rover's mass matrix.

    Args:
        client: The physics client.
        body: Rover body id.
        wheel_links: Link index of each wheel.
        wheel_axes: (n, 3) drive axis of each wheel in its link frame.
        model: The rover (wheel sizes, mass).
        soil: Soil under every wheel.
        relief: Undisturbed soil surface.
        gravity: Magnitude of gravity [m/s^2].
        time_step: Physics time step [s].
    """

    def __init__(self, client, body: int, wheel_links: list[int], wheel_axes: np.ndarray,
                 model: RoverModel, soil: Soil, relief: Relief, gravity: float,
                 time_step: float) -> None:
        self.client = client
        self.body = body
        self.links = list(wheel_links)
        self.local_axes = np.asarray(wheel_axes, dtype=float)
        self.names = [w.name for w in model.wheels]
        self.radius = np.array([w.radius for w in model.wheels])
        self.width = np.array([w.width for w in model.wheels])
        self.relief = relief
        self.time_step = float(time_step)
        self.flat = float(np.ptp(relief.heights)) == 0.0
        self.contact = WheelSoilContact(soil, self.radius, self.width, gravity=gravity)
        xmin, xmax, ymin, ymax = relief.extent
        shape = (int(np.ceil((ymax - ymin) / GRID_CELL)) + 1,
                 int(np.ceil((xmax - xmin) / GRID_CELL)) + 1)
        self.grid = SoilGrid((xmin, ymin), GRID_CELL, shape)
        self.vertical_mass = self._vertical_masses()
        self.bekker_modulus = np.array([soil.pressure_modulus(b) for b in self.width])
        self.damping = self._damping(model, soil, gravity)
        self.axle_map = axis_rotation_map(self.local_axes)
        n = len(self.links)
        self._relaxation_rate = np.array(-self.time_step / RELAXATION_LENGTH)
        self._step_per_mass = self.time_step / self.vertical_mass
        self._damping_onset_rate = np.array(1.0 / DAMPING_ONSET)
        self._reload_patch_step = (soil.reload_stiffness_Pa_m * self.width
                                   * np.sqrt(2.0 * self.radius) * self.time_step)
        self._virgin_stiffness_step = np.array((soil.n + 0.5) * self.time_step)
        self._flat_heading = np.zeros((n, 3))
        self._flat_heading_rows = (self._flat_heading[:, 0], self._flat_heading[:, 1])
        self.exponent = np.array(soil.n)
        self.reload_stiffness = np.array(soil.reload_stiffness_Pa_m)
        self.state = SoilState(*(np.zeros(n) for _ in range(7)), force=np.zeros((n, 3)))
        self.client_id = client._client
        self.surface_height = np.full(n, float(relief.heights.flat[0]))
        self.up = np.tile([0.0, 0.0, 1.0], (n, 1))
        self.rut = np.zeros(n)
        self.in_rut = False
        self.slips = np.zeros((3, n))  # slip, slip angle and engagement, relaxed
        self._kinematic_slips = np.zeros((3, n))
        self._kinematic_rows = tuple(self._kinematic_slips)
        self.vertical_speed = np.zeros(n)
        self.direction = np.ones(n)  # sense of rolling: forward until a wheel rolls back
        self.update_steps = max(1, round(GRID_UPDATE_PERIOD / self.time_step))
        self._half_radius = 0.5 * self.radius
        self.imprinted: np.ndarray | None = None
        self.steps = -1

    def _vertical_masses(self) -> np.ndarray:
        """Mass [kg] each wheel centre offers to a vertical force, from the mass matrix."""
        p = self.client
        movable = [j for j in range(p.getNumJoints(self.body))
                   if p.getJointInfo(self.body, j)[2] != pybullet.JOINT_FIXED]
        positions = [p.getJointState(self.body, j)[0] for j in movable]
        zeros = [0.0] * len(movable)
        inverse = np.linalg.inv(np.array(p.calculateMassMatrix(self.body, positions)))
        masses = []
        for link in self.links:
            linear, _ = p.calculateJacobian(self.body, link, [0.0, 0.0, 0.0], positions,
                                            zeros, zeros)
            row = np.array(linear)[2]
            masses.append(1.0 / float(row @ inverse @ row))
        return np.array(masses)

    def _damping(self, model: RoverModel, soil: Soil, gravity: float) -> np.ndarray:
        """Vertical damping [N s/m] from the soil stiffness at the static load.

        Bekker's static sinkage of a rigid wheel, z = (3 W / ((3 - n) b k sqrt(2 r)))
        ^ (2 / (2 n + 1)), gives the stiffness dW/dz = (n + 1/2) W / z.
        """
        load = model.mass_kg * gravity / len(model.wheels)
        n = soil.n
        sinkage = (3.0 * load / ((3.0 - n) * self.width * self.bekker_modulus
                                 * np.sqrt(2.0 * self.radius))) ** (2.0 / (2.0 * n + 1.0))
        stiffness = (n + 0.5) * load / sinkage
        return 2.0 * DAMPING_RATIO * np.sqrt(stiffness * self.vertical_mass)

    def _normal_force(self, sinkage: np.ndarray, static: np.ndarray,
                      vertical: np.ndarray) -> np.ndarray:
        """Normal force of this step, linearly implicit in each wheel's vertical motion.

        The force is the one at the end of the step (backward Euler on the soil's
        stiffness and damping), so the stiff reload line of a rut integrates stably at
        any time step. The rest of the rover's pull on the wheel is taken from its
        vertical acceleration over the last step.

        Args:
            sinkage: Sinkage of each wheel [m].
            static: Soil normal force at that sinkage [N].
            vertical: Vertical speed of each wheel centre along the normal [m/s].
        """
        depth = np.minimum(np.maximum(sinkage, _MIN_DEPTH), self.radius)
        # stiffness x dt of the contact patch: the virgin curve's W ~ h^(n + 1/2), or in a
        # rut, while on its reload line, the reload modulus times the patch's area
        stiffness_step = static * self._virgin_stiffness_step
        stiffness_step /= depth
        if self.in_rut:
            engaged = depth - self.rut
            on_reload = (self.reload_stiffness * engaged < self.bekker_modulus
                         * depth**self.exponent) & (self.rut > _ZERO)
            stiffness_step = np.where(
                on_reload, self._reload_patch_step * np.sqrt(np.maximum(engaged, _MIN_DEPTH)),
                stiffness_step)
        # backward Euler: F = static - (c + k dt) v', with v' = v + dt (F + rest) / m and
        # rest = m (v - v_previous) / dt - F_previous from the last step
        step_per_mass = self._step_per_mass
        predicted = vertical + (vertical - self.vertical_speed)
        predicted -= step_per_mass * self.state.normal_force
        resistance = np.minimum(sinkage * self._damping_onset_rate, _ONE)
        resistance *= self.damping
        resistance += stiffness_step  # c + k dt
        force = static - resistance * predicted
        resistance *= step_per_mass
        resistance += _ONE
        force /= resistance
        return np.maximum(force, _ZERO, out=force)

    def _imprint(self, bottom: np.ndarray, heading: np.ndarray, sinkage: np.ndarray,
                 in_soil: np.ndarray) -> None:
        """Imprint the ruts from each wheel's last imprint to its lowest point now."""
        previous = self.imprinted if self.imprinted is not None else bottom
        self.imprinted = bottom
        if not np.any(in_soil):
            return
        travel = bottom[:, :2] - previous[:, :2]
        distance = np.hypot(travel[:, 0], travel[:, 1])
        moved = distance > 1e-6
        angle = np.where(moved, np.arctan2(travel[:, 1], travel[:, 0]),
                         np.arctan2(heading[:, 1], heading[:, 0]))
        middle = 0.5 * (bottom + previous)
        depth = np.where(in_soil, self.contact.plastic_depth(sinkage, self.rut), 0.0)
        self.grid.imprint(middle[:, 0], middle[:, 1], angle, self.width, distance + GRID_CELL,
                          depth)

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
        n = len(rows)
        centre, velocity = rows[:, :3], rows[:, 7:10]
        axle = rotate_axes(rows[:, 3:7], self.axle_map)
        # speeds of the centre and of the rim along the axle: one product for both
        along_axle = (rows[:, 7:13].reshape(n, 2, 3) @ axle[:, :, None]).reshape(n, 2)
        lateral = along_axle[:, 0]
        rim = self.radius * along_axle[:, 1]
        if self.flat:
            # normal = up: heading = axle x up and the lowest rim point in closed form
            normal = self.up
            axle_z = axle[:, 2]
            horizontal = np.sqrt(np.maximum(_ONE - axle_z * axle_z, _MIN_HORIZONTAL))
            heading = self._flat_heading
            heading_x, heading_y = self._flat_heading_rows
            np.divide(axle[:, 1], horizontal, out=heading_x)
            np.divide(axle[:, 0], horizontal, out=heading_y)
            np.negative(heading_y, out=heading_y)
            sinkage = self.surface_height - centre[:, 2]
            sinkage += self.radius * horizontal
            forward = velocity[:, 0] * heading_x
            forward += velocity[:, 1] * heading_y
            vertical = velocity[:, 2]
        else:
            surface = self.relief.height_at(centre[:, 0], centre[:, 1])
            normal = self.relief.normal_at(centre[:, 0], centre[:, 1])
            heading = normalize_rows(cross_rows(axle, normal))
            down = normalize_rows(np.sum(normal * axle, axis=1, keepdims=True) * axle - normal)
            sinkage = surface - (centre[:, 2] + self.radius * down[:, 2])
            forward = np.einsum("ij,ij->i", velocity, heading)
            vertical = np.einsum("ij,ij->i", velocity, normal)
        if np.maximum.reduce(sinkage - self.radius) > 0.0:  # ndarray.any() costs more
            deep = self.names[int(np.argmax(sinkage - self.radius))]
            raise BoggedDownError(f"wheel {deep} sank deeper than its radius (bogged down)")

        # the faster of rim and centre sets the sense of rolling (the sign of their sum)
        # and the slip's reference speed; at rest the last sense holds, so that rounding
        # noise in the speeds of a wheel at rest does not pick it
        direction = np.copysign(_ONE, self.direction * _ROLLING_SPEED_HYSTERESIS + rim + forward)
        self.direction = direction
        magnitude_forward = np.abs(forward)
        speed = np.maximum(np.abs(rim), magnitude_forward)
        reference = np.maximum(speed, _SLIP_SPEED_FLOOR)
        kinematic = self._kinematic_slips
        kinematic_slip, kinematic_angle, kinematic_engagement = self._kinematic_rows
        np.multiply(speed, _INVERSE_SLIP_SPEED_FLOOR, out=kinematic_engagement)
        np.minimum(kinematic_engagement, _ONE, out=kinematic_engagement)
        np.subtract(rim, forward, out=kinematic_slip)
        kinematic_slip *= direction
        kinematic_slip /= reference
        np.maximum(kinematic_slip, _MIN_SLIP, out=kinematic_slip)
        np.minimum(kinematic_slip, _MAX_SLIP, out=kinematic_slip)
        np.arctan2(lateral, np.maximum(magnitude_forward, _SLIP_SPEED_FLOOR), out=kinematic_angle)
        # first-order relaxation over the distance rolled, integrated exactly; slip, slip
        # angle and engagement are the rows of one array
        settling = np.expm1(reference * self._relaxation_rate)  # -(1 - e^(-x / L))
        slips = self.slips - (kinematic - self.slips) * settling
        self.slips = slips
        slip, slip_angle, engagement = slips

        self.steps += 1
        update_grid = self.steps % self.update_steps == 0
        # the soil a wheel meets lies ahead of its centre; read every step, as the ruts
        # under a rolling wheel change with every step it rolls
        ahead = heading * (direction * self._half_radius)[:, None]
        ahead += centre
        self.rut = self.grid.rut_depth_at_points(ahead)
        self.in_rut = np.maximum.reduce(self.rut) > 0.0
        forces = self.contact.forces(sinkage, slip, slip_angle, self.rut)
        in_soil = sinkage > _ZERO
        normal_force = self._normal_force(sinkage, forces.normal_force, vertical)
        normal_force *= in_soil
        # the rolling wheel's tangential stresses fade out at rest (see SLIP_SPEED_FLOOR)
        drawbar_pull = direction * engagement
        resisting_torque = forces.resisting_torque * engagement
        lateral_force = forces.lateral_force * engagement
        drawbar_pull *= forces.drawbar_pull
        # force = N normal + DP heading + F_y axle, torque = -T about the spin, per wheel;
        # built as (3, n) rows: a per-wheel factor then broadcasts along the last axis
        axle_rows = axle.T
        total = heading.T * drawbar_pull
        total += axle_rows * lateral_force
        if self.flat:
            total[2] += normal_force
        else:
            total += normal.T * normal_force
        torque = axle_rows * (direction * resisting_torque)
        np.negative(torque, out=torque)
        body, world = self.body, pybullet.WORLD_FRAME
        for link, force, point, moment, touching in zip(
                self.links, total.T.tolist(), centre.tolist(), torque.T.tolist(),
                in_soil.tolist(), strict=True):
            if touching:  # positional arguments: keyword parsing costs per call
                pybullet.applyExternalForce(body, link, force, point, world, cid)
                pybullet.applyExternalTorque(body, link, moment, world, cid)

        if update_grid:
            if self.flat:
                bottom = centre.copy()
                bottom[:, 2] = self.surface_height - sinkage
            else:
                bottom = centre + self.radius[:, None] * down
            self._imprint(bottom, heading, sinkage, in_soil)

        self.vertical_speed = vertical
        state = self.state
        state.sinkage = np.maximum(sinkage, _ZERO)
        state.slip = slip
        state.slip_angle = slip_angle
        state.normal_force = normal_force
        state.drawbar_pull = drawbar_pull
        state.lateral_force = lateral_force
        state.resisting_torque = resisting_torque
        state.force = total.T
        return state
