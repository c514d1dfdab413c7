"""Interop with separate processes: `nacbot` on the ros2 bus vs plain rclpy clients (no nacbot code).

Starts the robot headless (`python -m agent.record.headless --bus ros2`) as a subprocess on a private
loopback-only DDS domain, and always kills it at the end.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.ros_clients import rosenv

REASON = rosenv.have_ros()
pytestmark = pytest.mark.skipif(REASON is not None, reason=REASON or "")
ROOT = Path(__file__).resolve().parents[1]
CLIENTS = ROOT / "tests" / "ros_clients"
ENV = {**os.environ, **rosenv.ros_env()}
HOSTILE: dict = {}  # what the hostile client saw, for the off-map check


class Robot:
    """`python -m agent.record.headless` as a child process."""

    def __init__(self, *args: str, log_dir: Path):
        self.log = open(log_dir / "robot.log", "w+")
        self.proc = subprocess.Popen([sys.executable, "-m", "agent.record.headless", "--bus", "ros2", *args],
                                     cwd=ROOT, env=ENV, stdout=subprocess.PIPE, stderr=self.log, text=True)

    def wait_ready(self, timeout: float = 240.0) -> None:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            line = self.proc.stdout.readline()
            if "nacbot: ready" in line:
                return
            if self.proc.poll() is not None:
                break
        raise AssertionError(f"robot did not start:\n{self.stderr()[-3000:]}")

    def stderr(self) -> str:
        self.log.flush()
        self.log.seek(0)
        return self.log.read()

    def stop(self) -> str:
        """SIGINT (clean shutdown, finishes the MCAP file), then kill; idempotent."""
        if self.log.closed:
            return ""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        rest = self.proc.stdout.read()
        self.proc.stdout.close()
        err = self.stderr()
        self.log.close()
        return rest + "\n" + err


def client(script: str, *args: str, timeout: float = 120.0) -> dict:
    p = subprocess.run([sys.executable, str(CLIENTS / script), *args], env=ENV, cwd="/",
                       capture_output=True, text=True, timeout=timeout + 30)
    lines = [ln for ln in p.stdout.splitlines() if ln.startswith("{")]
    assert p.returncode == 0 and lines, f"{script} failed ({p.returncode}):\n{p.stderr[-3000:]}"
    return json.loads(lines[-1])


@pytest.fixture(scope="module")
def robot(tmp_path_factory):
    """The whole robot on ros2, recording to MCAP; shared by the tests of this module."""
    path = tmp_path_factory.mktemp("rec") / "run.mcap"
    r = Robot("--scene", "demo", "--record", str(path), log_dir=path.parent)
    try:
        r.wait_ready()
        yield r, path
    finally:
        r.output = r.stop()


def test_camera_image_and_info_sizes_match(robot):
    out = client("rclpy_camera_client.py", "--timeout", "60")
    img, info = out["image"], out["info"]
    assert (img["height"], img["width"]) == (info["height"], info["width"]) and img["width"] > 0
    assert img["encoding"] == "rgb8" and img["len"] == img["height"] * img["step"] == img["height"] * img["width"] * 3
    assert img["frame_id"] == info["frame_id"] == "camera_link" and info["k"][0] > 0


def test_plain_rclpy_client_drives_the_robot(robot):
    out = client("rclpy_chat_client.py", "--text", "go to the red box", "--timeout", "120", timeout=120)
    assert out["sent"] and out["replies"], out
    assert out["max_cmd"] > 0.0, out
    assert out["moved"] > 0.05, out


def test_cyclone_dds_client_talks_and_reads_odom(robot):
    out = client("cyclone_client.py", "--domain", ENV["ROS_DOMAIN_ID"], "--text", "where are you", "--timeout", "60")
    assert out["published"] and out["odom_count"] >= 5 and out["child_frame_id"] == "base_link", out


def test_hostile_input_is_rejected_and_robot_stays_safe(robot):
    r, _ = robot
    out = client("rclpy_hostile_client.py", "--timeout", "60")
    print("hostile client saw:", json.dumps(out)[:2000])
    assert r.proc.poll() is None, "the robot process died"
    err = r.stderr()
    assert "is nan (must be finite)" in err or "non-finite" in err.lower(), err[-2000:]
    assert "limit 4000" in err and "messages/s" in err, err[-2000:]
    HOSTILE.update(out)
    # the off-map goal must not become motion that ends anywhere near (500, -500)
    after = client("cyclone_client.py", "--domain", ENV["ROS_DOMAIN_ID"], "--text", "stop", "--timeout", "30")
    assert abs(after["x"]) < 50 and abs(after["y"]) < 50


def test_off_map_goal_is_refused_by_the_ten(robot):
    assert HOSTILE, "the hostile-input test did not run"
    off_map = [s for s in HOSTILE["statuses"] if s[0] and s[0].startswith("goal_pose")]
    assert off_map and off_map[-1][1] == "failed", off_map[-5:]


def test_recording_of_the_run_reads_back(robot):
    """Runs last in this module: stops the robot and reads its MCAP file."""
    r, path = robot
    r.stop()
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        types = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
        counts = {summary.channels[k].topic: v for k, v in summary.statistics.channel_message_counts.items()}
        odoms = [m for _, ch, _, m in reader.iter_decoded_messages(topics=["/odom"])]
    assert types["/odom"] == "nav_msgs/msg/Odometry" and types["/tf"] == "tf2_msgs/msg/TFMessage"
    assert types["/scan"] == "sensor_msgs/msg/LaserScan" and types["/camera/color/image_raw"] == "sensor_msgs/msg/Image"
    assert counts["/odom"] > 20 and counts["/tf"] > 20 and counts["/scan"] > 2 and counts.get("/nac/user_text", 0) >= 1
    assert odoms[0].child_frame_id == "base_link"
