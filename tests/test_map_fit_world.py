"""In the launcher's wiring (SimNode, FloorPlanNode, TEN on one bus) the floor plan reaches the TEN before
its first scan, so the TEN's map is the building's size and holds every room (TenConfig.map_fit)."""
from __future__ import annotations

import numpy as np

from agent.core.bus import InProcBus
from sim.config import SimConfig
from sim.floorplan import FloorPlanNode
from sim.node import SimNode
from ten.node import TaskExecutionNode


def test_the_office_map_is_the_office():
    bus = InProcBus(realtime_factor=None)
    sim = SimNode(bus, "office", SimConfig(camera_hz=0.01))
    plan = FloorPlanNode(bus, sim.world.scene)
    ten = TaskExecutionNode(bus)
    try:
        bus.spin_until(lambda: ten.map is not None, timeout=2.0)
        m = ten.map
        pts = np.concatenate([np.asarray(r["polygon"], float) for r in plan.rooms])
        x0, y0 = m.origin
        x1, y1 = x0 + m.shape[1] * m.resolution, y0 + m.shape[0] * m.resolution
        assert x0 < pts[:, 0].min() - 1.9 and y0 < pts[:, 1].min() - 1.9
        assert x1 > pts[:, 0].max() + 1.9 and y1 > pts[:, 1].max() + 1.9
        assert m.shape[0] * m.resolution < 0.7 * ten.cfg.map_size  # 26 m, not 40 m: 0.42 of the cells
        assert (m.logodds != 0).any() and not bus.errors
    finally:
        for n in (ten, plan, sim):
            n.destroy()
        sim.world.close()
