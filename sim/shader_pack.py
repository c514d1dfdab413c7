"""The ``lean`` camera shader pack: SAPIEN's ``minimal`` pack without its image-based-lighting lookups.

``minimal`` adds diffuse and specular light from an environment cube map to every
pixel and samples the same map for the background. Our worlds set no environment
map, so those terms add exactly zero, yet on lavapipe the cube-map lookups are 45 %
of a frame (office, 320x240: 16.4 ms -> 9.2 ms). ``lean`` is built once per SAPIEN
version from the installed ``minimal`` pack with those lookups taken out; its
pictures are the same to the bit (tests/test_shader_pack.py renders both).
"""
from __future__ import annotations

import hashlib
import logging
import os
import shutil
import tempfile
from pathlib import Path

log = logging.getLogger("nacbot.sim")

# gbuffer.frag: everything from the world-space normal (used only by the IBL terms) up to the ambient term
_IBL_START = "  vec3 wnormal = mat3(cameraBuffer.viewMatrixInverse) * normal;\n"
_IBL_END = "  color += sceneBuffer.ambientLight.rgb * albedo.rgb;\n"
_MAIN = "void main() {"
# composite0.frag: the lit colour over a black background (what minimal gives without an environment map)
_COMPOSITE_MAIN = """void main() {
  vec4 color = texture(samplerColorRaw, inUV);
  outColor.rgb = color.rgb * color.a;
  outColor.a = color.a;
}
"""
VERSION = "1"  # bump when the edits change: the cache key


def _sapien_shader_root() -> Path:
    import sapien
    return Path(sapien.__file__).parent / "vulkan_shader"


def _patch(gbuffer: str, composite: str) -> tuple[str, str]:
    """The edited sources; ValueError when SAPIEN's sources no longer have the expected anchors."""
    a, b = gbuffer.find(_IBL_START), gbuffer.find(_IBL_END)
    if a < 0 or b < a or "IBL(" not in gbuffer[a:b]:
        raise ValueError("minimal/gbuffer.frag has no image-based-lighting block where expected")
    m = composite.find(_MAIN)
    if m < 0 or "getBackgroundColor(" not in composite[m:]:
        raise ValueError("minimal/composite0.frag has no background lookup where expected")
    return gbuffer[:a] + gbuffer[b:], composite[:m] + _COMPOSITE_MAIN


def cache_root() -> Path:
    """Where built packs live: $NACBOT_CACHE or ~/.cache/nacbot."""
    return Path(os.environ.get("NACBOT_CACHE") or Path.home() / ".cache" / "nacbot")


def lean_pack_dir(root: Path | None = None) -> str:
    """Path of the ``lean`` pack (built on first use; safe when several processes build it at once)."""
    src = _sapien_shader_root()
    g = (src / "minimal" / "gbuffer.frag").read_text()
    c = (src / "minimal" / "composite0.frag").read_text()
    key = hashlib.sha1((VERSION + g + c).encode()).hexdigest()[:12]
    base = (root or cache_root()) / "shaders" / f"lean-{key}"
    pack = base / "lean"
    if (pack / "gbuffer.frag").is_file():
        return str(pack)
    g2, c2 = _patch(g, c)
    base.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix="lean-", dir=base.parent))
    try:
        shutil.copytree(src / "common", tmp / "common")  # the packs include ../common/*.glsl
        shutil.copytree(src / "minimal", tmp / "lean")
        (tmp / "lean" / "gbuffer.frag").write_text(g2)
        (tmp / "lean" / "composite0.frag").write_text(c2)
        try:
            os.rename(tmp, base)  # atomic; fails when another process got there first
        except OSError:
            if not (pack / "gbuffer.frag").is_file():
                raise
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return str(pack)


def shader_dir(name: str) -> str:
    """What to pass to ``sapien.render.set_camera_shader_dir`` for the pack ``name``.

    ``lean`` falls back to ``minimal`` (same pictures, slower) with a warning when it cannot be built.
    """
    if name != "lean":
        return name
    try:
        return lean_pack_dir()
    except (OSError, ValueError) as e:
        log.warning("lean shader pack unavailable (%s); using SAPIEN's minimal pack", e)
        return "minimal"
