"""Plain rclpy client (no nacbot code): read one camera image and camera_info, print their sizes as JSON."""
import argparse
import json
import time

import rclpy
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import CameraInfo, Image


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--ns", default="")
    p.add_argument("--timeout", type=float, default=60.0)
    a = p.parse_args()
    pre = f"/{a.ns}" if a.ns else ""
    rclpy.init()
    node = rclpy.create_node("plain_camera_client")
    out = {}

    def on_image(m: Image) -> None:
        out["image"] = {"height": m.height, "width": m.width, "encoding": m.encoding, "step": m.step,
                        "len": len(m.data), "frame_id": m.header.frame_id}

    def on_info(m: CameraInfo) -> None:
        out["info"] = {"height": m.height, "width": m.width, "k": list(m.k), "frame_id": m.header.frame_id}

    node.create_subscription(Image, f"{pre}/camera/color/image_raw", on_image, qos_profile_sensor_data)
    node.create_subscription(CameraInfo, f"{pre}/camera/color/camera_info", on_info, qos_profile_sensor_data)
    end = time.monotonic() + a.timeout
    while time.monotonic() < end and not ("image" in out and "info" in out):
        rclpy.spin_once(node, timeout_sec=0.05)
    print(json.dumps(out), flush=True)
    node.destroy_node()
    rclpy.shutdown()


if __name__ == "__main__":
    main()
