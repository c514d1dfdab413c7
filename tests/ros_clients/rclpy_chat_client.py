"""Plain rclpy client (no nacbot code): say something on /nac/user_text, watch /nac/reply, /cmd_vel, /odom.

Prints one JSON line: {"replies", "max_cmd", "odom_count", "odom_start", "odom_end", "moved"}.
With --id the text goes out as an envelope {"text", "id"} (DESIGN §2) and only replies whose
"in_reply_to" is that id count as this client's ("replies"; every reply seen is in "all_replies").
"""
import argparse
import json
import math
import time

import rclpy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rclpy.qos import qos_profile_sensor_data
from std_msgs.msg import String


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--text", default="go to the red box")
    p.add_argument("--ns", default="")
    p.add_argument("--timeout", type=float, default=90.0)
    p.add_argument("--move", type=float, default=0.1, help="m the odometry must move before we stop watching")
    p.add_argument("--id", default="", help="send an envelope with this request id and keep only its replies")
    a = p.parse_args()
    pre = f"/{a.ns}" if a.ns else ""
    rclpy.init()
    node = rclpy.create_node("plain_chat_client")
    out = {"replies": [], "all_replies": [], "max_cmd": 0.0, "odom_count": 0, "odom_start": None, "odom_end": None, "moved": 0.0}

    def on_reply(m: String) -> None:
        d = json.loads(m.data)
        out["all_replies"].append(d)
        if not a.id or d.get("in_reply_to") == a.id:
            out["replies"].append(d)

    def on_cmd(m: Twist) -> None:
        out["max_cmd"] = max(out["max_cmd"], abs(m.linear.x), abs(m.angular.z))

    def on_odom(m: Odometry) -> None:
        xy = [m.pose.pose.position.x, m.pose.pose.position.y]
        out["odom_count"] += 1
        out["odom_start"] = out["odom_start"] or xy
        out["odom_end"] = xy
        out["moved"] = math.dist(out["odom_start"], xy)

    node.create_subscription(String, f"{pre}/nac/reply", on_reply, 10)
    node.create_subscription(Twist, f"{pre}/cmd_vel", on_cmd, 10)
    node.create_subscription(Odometry, f"{pre}/odom", on_odom, qos_profile_sensor_data)
    pub = node.create_publisher(String, f"{pre}/nac/user_text", 10)
    end = time.monotonic() + a.timeout
    sent = False
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.05)
        if not sent and pub.get_subscription_count() > 0 and out["odom_count"] > 0:
            time.sleep(0.5)  # let every reader of the LLMNode match before the one message goes out
            pub.publish(String(data=json.dumps({"text": a.text, "id": a.id}) if a.id else a.text))
            sent = True
        if out["replies"] and out["max_cmd"] > 0 and out["moved"] >= a.move:
            break
    out["sent"] = sent
    print(json.dumps(out), flush=True)
    node.destroy_node()
    rclpy.shutdown()


if __name__ == "__main__":
    main()
