"""The board's current flood and planned path, computed on the host from the known map.

The board sends a flood value with each WALLS message, but only for the cell it just sensed, so
cells kept the value from whenever they were last sensed (issue 20, defect 3: after a run the
goal showed 1). The host runs the planner code the emulator and the firmware share
(`emulator/planners`: the same BFS, the same tie order) over the map as learned, towards the
target the board is heading for in its current phase, and says which target that is.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from emulator.planners.floodfill import FloodFill, choose_next_direction
from emulator.planners.known_map import DIRECTION_NONE, DX, DY, KnownMap

START_CELL = (0, 0)


@dataclass(frozen=True)
class FloodTarget:
    cells: frozenset
    label: str                  # what the flood counts towards, for the maze view's title
    known_only: bool = False    # the speed run floods over known-open sides only


@dataclass
class Plan:
    target: FloodTarget
    flood: list = field(default_factory=list)        # distance per cell index, `unreachable` = none
    unreachable: int = 255
    path: list = field(default_factory=list)          # cells from the robot's to the target


def _cells_text(cells) -> str:
    cells = sorted(cells)
    if len(cells) == 1:
        return f"({cells[0][0]},{cells[0][1]})"
    xs, ys = [x for x, _ in cells], [y for _, y in cells]
    return f"({min(xs)},{min(ys)})-({max(xs)},{max(ys)})"


def current_target(phase: str, goal: frozenset, explore_target) -> FloodTarget:
    """The cells the board floods towards in `phase` (a RunPhase name): the start while
    returning, the goal over known-open sides in the speed run, otherwise the run's target (the
    one `t` set for the last exploration, else the maze goal)."""
    if phase == "RETURN":
        return FloodTarget(frozenset({START_CELL}), f"start {_cells_text({START_CELL})}")
    if phase == "SPEED_RUN":
        return FloodTarget(goal, f"goal {_cells_text(goal)}, known walls only", known_only=True)
    if explore_target is not None:
        return FloodTarget(frozenset({tuple(explore_target)}),
                           f"target {_cells_text({tuple(explore_target)})}")
    return FloodTarget(goal, f"goal {_cells_text(goal)}")


def known_map_of(width: int, height: int, walls) -> KnownMap:
    """The view's wall bytes (walls | known << 4, the board's format) with the outer border."""
    known = KnownMap(width, height)          # starts with the border known and closed
    for index, byte in enumerate(walls[:width * height]):
        known.cells[index] |= byte
    return known


def plan_for(view, explore_target=None) -> Plan:
    """Flood and path of the board's current target over what `view` has learned."""
    width, height = view.width, view.height
    target = current_target(view.phase_name(), view.goal, explore_target)
    known = known_map_of(width, height, view.walls)
    goals = sorted(y * width + x for x, y in target.cells if 0 <= x < width and 0 <= y < height)
    flood = FloodFill(width, height)
    flood.flood(known, goals, target.known_only)
    plan = Plan(target, list(flood.dist), flood.unreachable)
    telemetry = view.telemetry
    if telemetry is not None and view.in_maze(telemetry.cell_x, telemetry.cell_y):
        plan.path = path_along(known, plan.flood, flood.unreachable, telemetry.cell_x,
                               telemetry.cell_y, telemetry.heading % 4, target.known_only)
    return plan


def path_along(known: KnownMap, dist, unreachable: int, x: int, y: int, heading: int,
               known_only: bool) -> list:
    """Downhill from (x, y) to a cell at distance 0, as the planner picks (forward, right,
    left, back on ties); empty when (x, y) cannot reach the target."""
    width = known.width
    if dist[y * width + x] == unreachable:
        return []
    path = [(x, y)]
    for _ in range(len(dist)):
        if dist[y * width + x] == 0:
            break
        heading = choose_next_direction(known, dist, x, y, heading, known_only)
        if heading == DIRECTION_NONE:
            return []
        x, y = x + DX[heading], y + DY[heading]
        path.append((x, y))
    return path
