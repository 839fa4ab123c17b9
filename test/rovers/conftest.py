"""PyBullet loading of built rover models, shared by the rover tests."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import pybullet
import pytest

from rot_ros.rovers import RoverModel


@dataclass
class LoadedRover:
    """A rover model loaded in a DIRECT PyBullet client."""

    client: int
    body: int
    joint_index: dict[str, int]
    link_index: dict[str, int]

    def total_mass(self) -> float:
        return sum(
            pybullet.getDynamicsInfo(self.body, i, physicsClientId=self.client)[0]
            for i in range(-1, len(self.joint_index))
        )

    def link_frame_position(self, link: str) -> tuple[float, float, float]:
        state = pybullet.getLinkState(self.body, self.link_index[link],
                                      computeForwardKinematics=True,
                                      physicsClientId=self.client)
        return state[4]

    def stand(self, model: RoverModel, seconds: float = 1.0) -> tuple[float, float, float]:
        """Let the rover stand on the plane z = 0 under Mars gravity (3.71 m/s^2).

        Passive pivots are freed (their default motors off), gear pairs created, steering
        held at 0 and wheels braked. Returns the base height and base roll and pitch [rad].
        """
        client = self.client
        plane = pybullet.createCollisionShape(pybullet.GEOM_PLANE, physicsClientId=client)
        pybullet.createMultiBody(0.0, plane, physicsClientId=client)
        pybullet.setGravity(0.0, 0.0, -3.71, physicsClientId=client)
        for name in model.passive_joints:
            pybullet.setJointMotorControl2(self.body, self.joint_index[name],
                                           pybullet.VELOCITY_CONTROL, force=0.0,
                                           physicsClientId=client)
        for name in model.steer_joints:
            pybullet.setJointMotorControl2(self.body, self.joint_index[name],
                                           pybullet.POSITION_CONTROL, targetPosition=0.0,
                                           force=50.0, physicsClientId=client)
        for name in model.drive_joints:
            pybullet.setJointMotorControl2(self.body, self.joint_index[name],
                                           pybullet.VELOCITY_CONTROL, targetVelocity=0.0,
                                           force=model.max_drive_torque, physicsClientId=client)
        for joint_a, joint_b, ratio in model.gear_pairs:
            gear = pybullet.createConstraint(
                self.body, self.joint_index[joint_a], self.body, self.joint_index[joint_b],
                pybullet.JOINT_GEAR, [0, 1, 0], [0, 0, 0], [0, 0, 0], physicsClientId=client)
            pybullet.changeConstraint(gear, gearRatio=ratio, maxForce=10000.0,
                                      physicsClientId=client)
        for _ in range(int(seconds * 240)):
            pybullet.stepSimulation(physicsClientId=client)
        position, orientation = pybullet.getBasePositionAndOrientation(self.body,
                                                                       physicsClientId=client)
        roll, pitch, _ = pybullet.getEulerFromQuaternion(orientation)
        return position[2], roll, pitch


@pytest.fixture
def load_rover(tmp_path: Path) -> Iterator[Callable[..., LoadedRover]]:
    """Load models into one DIRECT client, the base origin at their rest height."""
    client = pybullet.connect(pybullet.DIRECT)

    def load(model: RoverModel, name: str = "rover") -> LoadedRover:
        path = model.write_urdf(tmp_path / f"{name}.urdf")
        body = pybullet.loadURDF(str(path), basePosition=[0.0, 0.0, model.base_height_m],
                                 flags=pybullet.URDF_USE_INERTIA_FROM_FILE,
                                 physicsClientId=client)
        joints, links = {}, {}
        for i in range(pybullet.getNumJoints(body, physicsClientId=client)):
            info = pybullet.getJointInfo(body, i, physicsClientId=client)
            joints[info[1].decode()] = i
            links[info[12].decode()] = i
        return LoadedRover(client, body, joints, links)

    yield load
    pybullet.disconnect(client)

