"""Objectives of rover designs: their definitions and how they are computed from a run."""

from rot_ros.objectives.definitions import OBJECTIVES, ObjectiveInfo, Sense

__all__ = ["OBJECTIVES", "ObjectiveInfo", "Sense"]
