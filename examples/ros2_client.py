"""How a ROS 2 node would ask ``bimnav serve`` for a path and turn it into a ``nav_msgs/Path``.

Plain Python with httpx, runnable without ROS::

    BIMNAV_URL=http://127.0.0.1:8080 BIMNAV_TOKEN=... python examples/ros2_client.py corridor.json 0.8,1.25 8.75,8.3

In a node, call :func:`plan_path` from a service callback or a timer and publish the result:
:func:`to_ros_path` fills a real ``nav_msgs.msg.Path`` when ``rclpy`` is importable (stamped
with the node's clock), and :func:`report_change` tells the service about a change the robot
saw (a pallet in the way), so the next plan of every robot avoids it.
"""

from __future__ import annotations

import os
import sys
from typing import Any

import httpx


def client(base_url: str | None = None, token: str | None = None, timeout_s: float = 30.0) -> httpx.Client:
    """An HTTP client for the service; the token comes from the environment, never the command line."""
    token = token or os.environ.get("BIMNAV_TOKEN")
    headers = {"Authorization": f"Bearer {token}"} if token else {}
    return httpx.Client(base_url=base_url or os.environ.get("BIMNAV_URL", "http://127.0.0.1:8080"),
                        headers=headers, timeout=timeout_s)


def plan_path(http: httpx.Client, model: str, start: tuple[float, float], goal: tuple[float, float],
              planner: str = "mha", robot_radius: float | None = None) -> tuple[dict[str, Any], int]:
    """``POST /v1/plan?format=nav2``: the path as nav_msgs/Path data and the scene version it used."""
    body: dict[str, Any] = {"model": model, "start": list(start), "goal": list(goal), "planner": planner,
                            "baseline": False}
    if robot_radius is not None:
        body["robot_radius"] = robot_radius
    r = http.post("/v1/plan", params={"format": "nav2"}, json=body)
    if r.status_code == 503:  # busy or over the time limit: back off and ask again
        raise RuntimeError(f"planner busy: {r.json()['error']}")
    if r.status_code != 200:
        raise ValueError(f"{r.status_code}: {r.json()['error']}")  # one line, as the CLI prints it
    return r.json(), int(r.headers["X-Bimnav-Scene-Version"])


def report_change(http: httpx.Client, model: str, change: dict[str, Any]) -> int:
    """``POST /v1/models/{model}/changes`` with one change (needs a write token); the new scene version."""
    r = http.post(f"/v1/models/{model}/changes", json={"changes": [change]})
    if r.status_code != 200:
        raise ValueError(f"{r.status_code}: {r.json()['error']}")
    return int(r.json()["scene_version"])


def to_ros_path(msg: dict[str, Any], stamp: Any = None) -> Any:
    """A ``nav_msgs.msg.Path`` from the service's answer (the plain dict when rclpy is not installed)."""
    try:
        from geometry_msgs.msg import PoseStamped
        from nav_msgs.msg import Path
    except ImportError:
        return msg
    path = Path()
    path.header.frame_id = msg["header"]["frame_id"]
    if stamp is not None:
        path.header.stamp = stamp
    for p in msg["poses"]:
        pose = PoseStamped()
        pose.header.frame_id = p["header"]["frame_id"]
        if stamp is not None:
            pose.header.stamp = stamp
        pos, q = p["pose"]["position"], p["pose"]["orientation"]
        pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = pos["x"], pos["y"], pos["z"]
        pose.pose.orientation.x, pose.pose.orientation.y = q["x"], q["y"]
        pose.pose.orientation.z, pose.pose.orientation.w = q["z"], q["w"]
        path.poses.append(pose)
    return path


# In an rclpy node (sketch):
#
#     self.pub = self.create_publisher(Path, "/bimnav/plan", 1)
#     msg, version = plan_path(self.http, "site.ifc", (x0, y0), (x1, y1))
#     self.pub.publish(to_ros_path(msg, self.get_clock().now().to_msg()))
#
# and when the robot's sensors find the corridor blocked:
#
#     report_change(self.http, "site.ifc", {"op": "add", "id": "pallet-17", "family": "Pallet",
#                                           "danger": 0.3, "box": {"x": 8.6, "y": 4.5, "width": 1.2, "depth": 0.8}})


def main(argv: list[str]) -> int:
    if len(argv) != 3:
        print("usage: python examples/ros2_client.py MODEL X,Y X,Y  (BIMNAV_URL, BIMNAV_TOKEN from the environment)")
        return 2
    model, start, goal = argv[0], tuple(map(float, argv[1].split(","))), tuple(map(float, argv[2].split(",")))
    with client() as http:
        msg, version = plan_path(http, model, start, goal)  # type: ignore[arg-type]
    path = to_ros_path(msg)
    poses = msg["poses"]
    print(f"scene version {version}: {len(poses)} poses in frame {msg['header']['frame_id']!r}, "
          f"from ({poses[0]['pose']['position']['x']}, {poses[0]['pose']['position']['y']}) "
          f"to ({poses[-1]['pose']['position']['x']}, {poses[-1]['pose']['position']['y']}); {type(path).__name__}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
