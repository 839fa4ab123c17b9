"""The additional masses of cabling, actuators and electronics (ROT reference, Table 2).

Each is lumped at its location in the rover model; the keys are the ``mass_breakdown``
entries of a built rover.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class AdditionalMass:
    """One row of the additional-mass table.

    Attributes:
        description: What the mass is.
        mass: Mass of one item [kg].
        quantity: Items per rover.
        location: Where each item is lumped.
    """

    description: str
    mass: float
    quantity: int
    location: str

    @property
    def total(self) -> float:
        """Mass of all items [kg]."""
        return self.mass * self.quantity


DRIVE_JOINT = AdditionalMass("drive joint", 2.60, 6, "wheel hubs")
FRONT_BOGIE_ELECTRONICS = AdditionalMass(
    "front bogie cables and electronics", 2.61, 2, "front (side) bogies"
)
TRANSVERSAL_BOGIE_ELECTRONICS = AdditionalMass(
    "transversal bogie cables and electronics", 1.82, 1, "transversal connection"
)
DEPLOYMENT_STEERING_JOINT = AdditionalMass(
    "deployment and steering joints", 3.12, 6, "deployment/steering joints"
)

ADDITIONAL_MASSES: dict[str, AdditionalMass] = {
    "drive_joints": DRIVE_JOINT,
    "front_bogie_cables_electronics": FRONT_BOGIE_ELECTRONICS,
    "transversal_bogie_cables_electronics": TRANSVERSAL_BOGIE_ELECTRONICS,
    "deployment_steering_joints": DEPLOYMENT_STEERING_JOINT,
}
"""Breakdown key -> table row."""
