"""QoS profiles of the rot_ros graph, one per kind of data.

- *latched*: the last value of each publisher reaches subscribers that join later
  (heartbeats, ``robot_description``, terrain markers).
- *log*: every message of a run reaches late joiners (designs, results, generation
  summaries), so a recorder or a dashboard started mid-run still sees the whole run.
- *telemetry*: recent samples only; a slow subscriber loses old samples rather than
  slowing the simulation.
- *requests*: a service's queue of requests, deep enough that a flood is answered.
"""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

LOG_DEPTH = 100_000
"""History kept by *log* publishers: more than the designs x scenarios of a large study."""


def latched(depth: int = 1) -> QoSProfile:
    """Reliable, transient-local, keep the last ``depth`` messages.

    Args:
        depth: Messages kept per publisher; subscribers to a topic with many latched
            publishers (the heartbeats) need one slot per publisher.
    """
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def log() -> QoSProfile:
    """Reliable, transient-local, deep history: the messages of a whole run."""
    return latched(LOG_DEPTH)


def telemetry(depth: int = 10) -> QoSProfile:
    """Reliable, volatile, keep the last ``depth`` samples."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


def requests(depth: int) -> QoSProfile:
    """Reliable, volatile, keep the last ``depth`` requests: a service under a flood."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)
