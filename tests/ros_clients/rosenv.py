"""Loopback-only DDS environment for nacbot's ROS tests (Fast DDS and Cyclone DDS), one domain per run."""
from __future__ import annotations

import os
from pathlib import Path

HERE = Path(__file__).resolve().parent
CYCLONE_LOOPBACK = ('<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface address="127.0.0.1"/>'
                    '</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>'
                    '<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>'
                    '<Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>')


def ros_env(domain_id: int | None = None) -> dict[str, str]:
    """Variables that keep every DDS participant of a test on 127.0.0.1 in its own domain."""
    dom = domain_id if domain_id is not None else 10 + os.getpid() % 90
    return {"ROS_DOMAIN_ID": str(dom), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
            "FASTRTPS_DEFAULT_PROFILES_FILE": str(HERE / "loopback.xml"),
            "CYCLONEDDS_URI": CYCLONE_LOOPBACK, "RMW_IMPLEMENTATION": "rmw_fastrtps_cpp",
            "HF_HUB_OFFLINE": "1", "TRANSFORMERS_OFFLINE": "1", "PYTHONUNBUFFERED": "1"}


def apply(domain_id: int | None = None) -> dict[str, str]:
    """Set :func:`ros_env` in this process (before rclpy or cyclonedds start)."""
    env = ros_env(domain_id)
    os.environ.update(env)
    return env


def have_ros() -> str | None:
    """None when the optional ros extra is importable, else the reason to skip."""
    try:
        import rclpy  # noqa: F401
        import std_msgs.msg  # noqa: F401
        import nav_msgs.msg  # noqa: F401
        import sensor_msgs.msg  # noqa: F401
        import geometry_msgs.msg  # noqa: F401
        import cyclonedds  # noqa: F401
        import mcap  # noqa: F401
        import rosbags  # noqa: F401
    except ImportError as e:
        return f"optional ros extra not installed ({e}); pip install 'nacbot[ros]'"
    return None
