"""CLI helpers the launcher calls for ``nacbot scenes``, ``nacbot scene show S`` and ``bench --suite sim``."""
from __future__ import annotations

import argparse
import json
import sys

from sim.scene import SceneError, list_scenes, load_scene


def scenes_text() -> str:
    """``nacbot scenes``: one scene name per line."""
    return "\n".join(list_scenes())


def scene_show_text(name: str) -> str:
    """``nacbot scene show S``: the DESIGN §4 JSON document (raises SceneError)."""
    return json.dumps(load_scene(name).to_json(), indent=1)


def main(argv: list[str] | None = None) -> int:
    """``python -m sim scenes | show S | topdown S OUT.png | bench [SECONDS] [SCENE]``."""
    ap = argparse.ArgumentParser(prog="python -m sim")
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("scenes")
    sh = sub.add_parser("show")
    sh.add_argument("scene")
    td = sub.add_parser("topdown")
    td.add_argument("scene")
    td.add_argument("out")
    be = sub.add_parser("bench")
    be.add_argument("duration", type=float, nargs="?", default=30.0)
    be.add_argument("scene", nargs="?", default="office")
    a = ap.parse_args(argv)
    try:
        if a.cmd == "scenes":
            print(scenes_text())
        elif a.cmd == "show":
            print(scene_show_text(a.scene))
        elif a.cmd == "topdown":
            from PIL import Image
            from sim.groundtruth import topdown_image
            Image.fromarray(topdown_image(load_scene(a.scene))).save(a.out)
        else:
            from sim.bench import run_sim_bench
            run_sim_bench(a.duration, a.scene)
    except SceneError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0
