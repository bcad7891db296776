"""The outcome of one HIL maze run: what happened, how it compares, how fast, and the board's
timing figures; as lines for people and as a JSON-ready dict."""
from __future__ import annotations

from dataclasses import asdict, dataclass, field


@dataclass
class HilOutcome:
    maze: str
    width: int
    height: int
    algorithm: str
    target: tuple[int, int] | None
    mode: str                                # "protocol" (HIL messages) or "pins" (co-simulation)
    board: str                               # the HELLO's board kind
    shortest_cells: int | None = None        # true shortest path, start to target
    expected_exploration_moves: int = 0      # the cell-level simulator's exploration
    exploration_result: str = ""             # the final ACK of START_EXPLORE (OK, FAILED, ...)
    exploration_moves: list = field(default_factory=list)      # (x, y, heading) per CELL_ENTERED
    exploration_cells_by_phase: dict = field(default_factory=dict)
    exploration_difference: str | None = None  # vs the cell-level simulator; None = identical
    goal_reached_sim_s: float | None = None
    returned_sim_s: float | None = None
    proven_cells: int | None = None
    exploration_sim_s: float = 0.0
    speed_run_result: str = ""
    speed_run_moves: list = field(default_factory=list)
    speed_run_reached_goal: bool = False
    speed_run_difference: str | None = None
    speed_run_sim_s: float = 0.0
    collisions: list = field(default_factory=list)
    resent_frames: int = 0
    sim_s: float = 0.0
    wall_s: float = 0.0
    diagnostics: dict | None = None
    simulator: dict | None = None            # the simavr harness's measurements, when we own it
    failures: list = field(default_factory=list)

    @property
    def reached_goal(self) -> bool:
        return self.goal_reached_sim_s is not None

    @property
    def returned(self) -> bool:
        return self.returned_sim_s is not None and self.exploration_result == "OK"

    @property
    def speed_run_cells(self) -> int:
        return len(self.speed_run_moves)

    @property
    def speed_run_is_shortest(self) -> bool:
        return (self.speed_run_result == "OK" and self.speed_run_reached_goal
                and self.shortest_cells is not None and self.speed_run_cells == self.shortest_cells)

    @property
    def sim_s_per_wall_s(self) -> float:
        return self.sim_s / self.wall_s if self.wall_s > 0 else 0.0

    @property
    def success(self) -> bool:
        """Goal reached, back at the start, the speed run along the shortest path, no collision,
        nothing failed."""
        return (self.reached_goal and self.returned and self.speed_run_is_shortest
                and not self.collisions and not self.failures)

    def lines(self) -> list[str]:
        target = f" target {self.target[0]},{self.target[1]}" if self.target else ""
        out = [f"{self.maze} ({self.width}x{self.height}), {self.algorithm}{target}, "
               f"{self.mode} HIL with the {self.board.lower()} board"]
        goal = f"at {self.goal_reached_sim_s:.1f} s simulated" if self.reached_goal else "NO"
        back = f"at {self.returned_sim_s:.1f} s simulated" if self.returned else "NO"
        out.append(f"goal reached: {goal}; returned to the start: {back}")
        phases = ", ".join(f"{name} {count}" for name, count in
                           self.exploration_cells_by_phase.items()) or "none"
        same = "identical to" if self.exploration_difference is None else \
            f"differs from ({self.exploration_difference})"
        out.append(f"exploration: {self.exploration_result or 'not run'}, "
                   f"{len(self.exploration_moves)} cells ({phases}), {same} the cell-level "
                   f"simulator's {self.expected_exploration_moves}")
        if self.speed_run_result:
            verdict = "= the shortest path" if self.speed_run_is_shortest else \
                f"!= the shortest path ({self.shortest_cells})"
            out.append(f"speed run: {self.speed_run_result}, {self.speed_run_cells} cells "
                       f"{verdict}, {self.speed_run_sim_s:.1f} s simulated")
        else:
            out.append(f"speed run: not run (shortest path {self.shortest_cells} cells)")
        out.append(f"collisions: {len(self.collisions)}"
                   + (f" (first: {self.collisions[0]})" if self.collisions else ""))
        out.append(f"time: {self.sim_s:.1f} s simulated in {self.wall_s:.1f} s wall = "
                   f"{self.sim_s_per_wall_s:.2f} simulated s per wall s; "
                   f"{self.resent_frames} HIL frames sent again")
        if self.diagnostics:
            d = self.diagnostics
            out.append(f"board DIAGNOSTICS: flood fill {d['flood_cycles']} cycles, control tick "
                       f"max {d['tick_cycles_max']} / last {d['tick_cycles_last']} cycles, "
                       f"rx ok {d['rx_frames_ok']} bad {d['rx_frames_bad']}, "
                       f"ticks overrun {d['ticks_overrun']}")
        if self.simulator:
            for line in self.simulator.get("summary", []):
                out.append(f"simavr: {line}")
        for failure in self.failures:
            out.append(f"FAILED: {failure}")
        out.append("PASS" if self.success else "FAIL")
        return out

    def to_record(self) -> dict:
        record = asdict(self)
        record.update(reached_goal=self.reached_goal, returned=self.returned,
                      speed_run_cells=self.speed_run_cells,
                      speed_run_is_shortest=self.speed_run_is_shortest,
                      sim_s_per_wall_s=self.sim_s_per_wall_s, success=self.success)
        return record
