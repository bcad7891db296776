"""The harness's measurements: simulated time and speed, stack high-water mark, and the cycle
counts of the regions the firmware marks on the debug pin (docs/SIM.md), parsed from its JSON."""
from __future__ import annotations

import json
from dataclasses import dataclass


@dataclass(frozen=True)
class RegionStats:
    region_id: int
    count: int
    min_cycles: int
    mean_cycles: float
    max_cycles: int
    last_cycles: int
    total_cycles: int


@dataclass(frozen=True)
class SimStats:
    cycles: int
    frequency_hz: int
    simulated_s: float
    wall_s: float
    sim_s_per_wall_s: float
    cpu_s: float
    sim_s_per_cpu_s: float
    resets: int
    state: str
    stack_unused_bytes: int
    static_end: int
    stack_lowest_touched: int
    ramend: int
    regions: dict[int, RegionStats]
    raw: dict

    @classmethod
    def from_json(cls, text: str) -> "SimStats":
        data = json.loads(text)
        stack = data["stack"]
        regions = {int(key): RegionStats(region_id=int(key), **value)
                   for key, value in data["regions"].items()}
        return cls(cycles=data["cycles"], frequency_hz=data["frequency_hz"],
                   simulated_s=data["simulated_s"], wall_s=data["wall_s"],
                   sim_s_per_wall_s=data["sim_s_per_wall_s"], cpu_s=data["cpu_s"],
                   sim_s_per_cpu_s=data["sim_s_per_cpu_s"], resets=data["resets"],
                   state=data["state"], stack_unused_bytes=stack["unused_bytes"],
                   static_end=stack["static_end"], stack_lowest_touched=stack["lowest_touched"],
                   ramend=stack["ramend"], regions=regions, raw=data)

    def summary_lines(self, region_names: dict[int, str] | None = None) -> list[str]:
        """Human-readable lines, e.g. for `gs sim` after the run."""
        names = region_names or {}
        lines = [
            f"simulated {self.simulated_s:.3f} s ({self.cycles} cycles at {self.frequency_hz} Hz) "
            f"in {self.wall_s:.3f} s wall: {self.sim_s_per_wall_s:.2f} simulated s per wall s "
            f"({self.sim_s_per_cpu_s:.2f} per CPU s of the harness)",
            f"MCU {self.state}, {self.resets} resets",
            f"stack high-water: {self.stack_unused_bytes} bytes of SRAM never used "
            f"(static data ends at 0x{self.static_end:04x}, lowest stack byte written "
            f"0x{self.stack_lowest_touched:04x}, RAMEND 0x{self.ramend:04x})",
        ]
        if not self.regions:
            lines.append("no measured regions (the firmware did not pulse the debug pin D13)")
        for region_id, region in sorted(self.regions.items()):
            label = names.get(region_id, f"region {region_id}")
            lines.append(
                f"{label}: {region.count} times, cycles min {region.min_cycles} "
                f"mean {region.mean_cycles:.1f} max {region.max_cycles} "
                f"(max {region.max_cycles / self.frequency_hz * 1e6:.1f} us)")
        return lines
