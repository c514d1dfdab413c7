"""The models backend (BLIP-2 + CLIP + SAM) through tiny random models saved in the real on-disk formats."""
from __future__ import annotations

import dataclasses
import json
import os

import numpy as np
import pytest

from agent.core.bus import InProcBus
from agent.core.msgs import String
from vlmnode import synthetic as syn
from vlmnode.backends import make_backend
from vlmnode.config import VlmConfig
from vlmnode.frame import Frame
from vlmnode.memory import ObjectMemory
from vlmnode.pipeline import Pipeline
from vlmnode.tiny import build_tiny_models
from vlmnode.node import VLMNode

W, H = 320, 240
K = syn.intrinsics(W, H, 65.0)
T_BC = syn.base_to_optical()


@pytest.fixture(scope="module")
def paths(tmp_path_factory):
    return build_tiny_models(str(tmp_path_factory.mktemp("tiny_models")))


def _cfg(paths, **kw):
    return VlmConfig(backend="models", device="cpu", sam_min_score=-1e9, **paths, **kw)


def test_node_runs_whole_models_pipeline(paths):
    bus = InProcBus(realtime_factor=None)
    node = VLMNode(bus, _cfg(paths))
    dets, objs = [], []
    bus.subscribe("/vlm/detections", String, lambda m: dets.append(json.loads(m.data)))
    bus.subscribe("/vlm/objects", String, lambda m: objs.append(json.loads(m.data)))
    scene = syn.demo_scene()
    for topic, msg in syn.frame_messages(scene, 0.2, (0.5, 0.0, 0.0), K, W, H, T_BC):
        if topic != "/camera/segmentation/image_raw":  # a real robot has no segmentation image
            bus.publish(topic, msg)
    bus.spin_until(lambda: bool(dets), timeout=1.0, wall_timeout=120.0)
    assert bus.errors == [] and dets[0]["perception"] == "models"
    assert dets[0]["objects"], "tiny SAM proposed no region"
    for d in dets[0]["objects"]:
        assert d["uncertain"] == (d["confidence"] < 0.65)
        assert d["label"] in node.cfg.vocabulary and np.all(np.isfinite(d["position"]))
        assert d["id"].startswith(d["label"] + "_") and d["mask_area"] >= node.cfg.min_mask_px
    assert objs and objs[-1][0]["room"] is None  # rooms are unknown in models mode
    fut = bus.call_async("/vlm/describe", {})
    bus.spin_until(fut.done, timeout=1.0, wall_timeout=10.0)
    assert fut.result()["perception"] == "models" and "(perception: models)" in fut.result()["text"]
    assert set(node.backend.timings) >= {"segment_ms", "caption_ms", "verify_ms"}


def test_threshold_rule_and_stages(paths):
    cfg = _cfg(paths, threshold=0.0)
    backend = make_backend("models", cfg)
    scene = syn.demo_scene()
    t_map_cam = syn.planar(0.5, 0.0, 0.0) @ T_BC
    rgb, depth, _ = scene.render(K, W, H, t_map_cam)
    frame = Frame(0.0, rgb, depth, K, t_map_cam)
    res = Pipeline(cfg, backend, ObjectMemory(cfg)).run(frame)
    assert res.detections and not any(d.uncertain for d in res.detections)
    for d in res.detections:
        probs = [p for _, p in d.candidates]
        assert probs == sorted(probs, reverse=True) and d.confidence == pytest.approx(probs[0])
        assert d.mask.shape == (H, W) and d.mask.dtype == bool
        assert set(d.attributes) <= set(cfg.colours) | set(cfg.materials)
    backend.cfg = dataclasses.replace(cfg, threshold=0.99)
    res = Pipeline(backend.cfg, backend, ObjectMemory(backend.cfg)).run(frame)
    assert all(d.uncertain == (d.confidence < 0.99) for d in res.detections)
    assert any(d.uncertain for d in res.detections)


def test_missing_model_files_name_the_file(paths, tmp_path):
    with pytest.raises(FileNotFoundError, match="open_clip_config.json"):
        make_backend("models", _cfg({**paths, "clip_model": f"local-dir:{tmp_path}"}))
    with pytest.raises(FileNotFoundError, match="weights"):
        make_backend("models", _cfg({**paths, "clip_model": "ViT-B-32", "clip_pretrained": str(tmp_path / "x.bin")}))
    with pytest.raises(FileNotFoundError, match="config.json"):
        make_backend("models", _cfg({**paths, "blip2_path": str(tmp_path)}))
    with pytest.raises(FileNotFoundError, match=r"\.pth"):
        make_backend("models", _cfg({**paths, "sam_checkpoint": str(tmp_path / "sam.pth")}))
    with pytest.raises(ValueError, match="choices: .*vit_b"):
        make_backend("models", _cfg({**paths, "sam_model_type": "vit_xxl"}))
