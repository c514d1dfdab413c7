"""Plain rclpy client (no nacbot code) that misbehaves: NaN and off-map goals, a huge string, a 1 kHz flood.

Watches /cmd_vel meanwhile; prints JSON {"sent": {...}, "max_cmd", "status"} (last /ten/status) and
"replies": how many final /nac/reply messages came back, how many said the request was dropped by the
rate limit and how many refused it as too long (every request gets one reply: none is dropped silently).
"""
import argparse
import json
import math
import time

import rclpy
from geometry_msgs.msg import PoseStamped, Twist
from std_msgs.msg import String


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--ns", default="")
    p.add_argument("--timeout", type=float, default=30.0)
    a = p.parse_args()
    pre = f"/{a.ns}" if a.ns else ""
    rclpy.init()
    node = rclpy.create_node("plain_hostile_client")
    out = {"sent": {}, "max_cmd": 0.0, "status": None, "statuses": [],
           "replies": {"final": 0, "too_many": 0, "too_long": 0}}

    def on_reply(m: String) -> None:
        d = json.loads(m.data)
        if d.get("final"):
            out["replies"]["final"] += 1
            out["replies"]["too_many"] += "too many requests" in d.get("text", "")
            out["replies"]["too_long"] += "limit 4000" in d.get("text", "")

    def on_cmd(m: Twist) -> None:
        out["max_cmd"] = max(out["max_cmd"], abs(m.linear.x), abs(m.angular.z))

    def on_status(m: String) -> None:
        out["status"] = json.loads(m.data)
        goal = out["status"].get("goal") or {}
        out["statuses"].append([goal.get("id") if isinstance(goal, dict) else None, out["status"].get("state"),
                                out["status"].get("message")])

    node.create_subscription(Twist, f"{pre}/cmd_vel", on_cmd, 10)
    node.create_subscription(String, f"{pre}/ten/status", on_status, 10)
    node.create_subscription(String, f"{pre}/nac/reply", on_reply, 2000)
    goal = node.create_publisher(PoseStamped, f"{pre}/goal_pose", 10)
    text = node.create_publisher(String, f"{pre}/nac/user_text", 1000)
    end = time.monotonic() + a.timeout
    while time.monotonic() < end and not (goal.get_subscription_count() and text.get_subscription_count()):
        rclpy.spin_once(node, timeout_sec=0.05)
    time.sleep(1.0)

    def spin(s: float) -> None:
        t = time.monotonic() + s
        while time.monotonic() < t:
            rclpy.spin_once(node, timeout_sec=0.01)

    g = PoseStamped()
    g.header.frame_id = "map"
    g.pose.orientation.w = 1.0
    g.pose.position.x = math.nan
    goal.publish(g)
    out["sent"]["nan_goal"] = 1
    spin(1.0)
    g.pose.position.x, g.pose.position.y = 500.0, -500.0
    goal.publish(g)
    out["sent"]["off_map_goal"] = 1
    spin(2.0)
    text.publish(String(data="go to the red box " * 100_000))
    out["sent"]["huge_text"] = 1
    spin(1.0)
    for i in range(1000):
        text.publish(String(data="what do you see"))
        time.sleep(0.001)
    out["sent"]["flood"] = 1000
    spin(3.0)
    print(json.dumps(out), flush=True)
    node.destroy_node()
    rclpy.shutdown()


if __name__ == "__main__":
    main()
