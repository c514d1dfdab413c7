"""The layers hold: `lint-imports` (import-linter) checks the contracts in pyproject.toml."""
from __future__ import annotations

import re
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LINT = Path(sys.executable).parent / "lint-imports"


def _lint(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(LINT), "--no-cache", *args], cwd=ROOT, capture_output=True, text=True, timeout=300)


def test_import_contracts_are_kept():
    r = _lint()
    assert r.returncode == 0, r.stdout[-6000:] + r.stderr[-2000:]
    assert "0 broken" in r.stdout and "Layers" in r.stdout


def test_the_layers_contract_catches_a_violation(tmp_path):
    """The tool really checks: the same layers without their ignore list are broken (today's debt)."""
    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["importlinter"]
    layers = next(c for c in cfg["contracts"] if c["id"] == "layers")
    lines = ["[tool.importlinter]", f"root_packages = {cfg['root_packages']!r}".replace("'", '"'),
             "[[tool.importlinter.contracts]]", 'id = "layers"', 'name = "layers"', 'type = "layers"',
             "layers = [" + ", ".join(f'"{x}"' for x in layers["layers"]) + "]"]
    (tmp_path / "il.toml").write_text("\n".join(lines) + "\n", encoding="utf-8")
    r = _lint("--config", str(tmp_path / "il.toml"))
    assert r.returncode != 0 and "BROKEN" in r.stdout


def test_every_ignored_import_says_why():
    """Each ignored import sits under a "# pending: <why>" or "# by design: <why>" comment."""
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    for block in re.findall(r"ignore_imports = \[(.*?)\n\]", text, flags=re.S):
        reason = None
        for ln in (ln.strip() for ln in block.splitlines() if ln.strip()):
            if ln.startswith("#"):
                if ln.startswith(("# pending:", "# by design:")):
                    reason = ln
                continue
            assert reason is not None, f"{ln} has no '# pending:' / '# by design:' reason above it"


def test_core_and_nacgui_import_nothing_above_them():
    """agent.core is the bottom; the page never imports the language stack (it parses no language)."""
    code = ("import sys, agent.core.topics, agent.core.payloads, agent.core.geometry, nacgui.app\n"
            "bad = ('agent.llm', 'ten', 'vlmnode', 'sim', 'rag', 'agent.launcher', 'agent.bench')\n"
            "print(sorted(m for m in sys.modules if any(m == b or m.startswith(b + '.') for b in bad)))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip() == "[]", out.stdout
