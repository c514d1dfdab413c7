"""Settings of the MCAP recorder."""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class RecordConfig:
    """What `nacbot run --record FILE.mcap` / `python -m agent.record` write."""
    path: str = "nacbot.mcap"                  # output MCAP file
    compression: str = "zstd"                  # zstd | lz4 | none
    chunk_size: int = 4 * 1024 * 1024          # bytes per MCAP chunk
    exclude: list[str] = field(default_factory=list)   # topic names not to record
    extra_topics: dict[str, str] = field(default_factory=dict)  # topic -> ros_type, beyond the known set
    check_payloads: bool = True                # validate JSON payloads (recorded anyway; bad ones counted)

    def __post_init__(self) -> None:
        if self.compression not in ("zstd", "lz4", "none"):
            raise ValueError(f"unknown compression {self.compression!r}; known: {sorted(('zstd', 'lz4', 'none'))}")
        if self.chunk_size <= 0:
            raise ValueError(f"RecordConfig.chunk_size must be > 0 bytes, got {self.chunk_size}")
