"""Planning glue between the state machine and the planners of docs/PLANNERS.md.

The navigator owns no planner logic: a run (`begin_strategy`) is driven by `ContestStrategy`
(flood fill or DFS search, explore until proven, return); a commanded return
(`begin_return`) follows a `FloodFill` from the start cell; a speed run (`begin_speed_run`)
takes `speed_run_path` over known-open sides and merges equal directions into straight
multi-cell moves. `step()` is called at each cell centre and returns the next absolute
direction or DIRECTION_NONE; what happened in the step is left in flags (`goal_reached_now`,
`phase_changed_now`, `proven_length`, `backtracked_now`, `outcome`, `fail_reason`) for the
controller to turn into events. The learned walls survive from run to run until `reset_map()`.
C++ mirror: `navigator.h`.
"""
from __future__ import annotations

from emulator.planners import (
    ALGORITHM_DFS, DIRECTION_NONE, ContestStrategy, DfsState, FloodFill, KnownMap, Phase,
    choose_next_direction, speed_run_path,
)
from emulator.planners.known_map import DX, DY
from protocol.schema import ENUM_BY_NAME

RUN_NONE = 0
RUN_STRATEGY = 1  # search / explore / return of start_explore
RUN_RETURN = 2  # return_to_start
RUN_SPEED = 3  # speed_run

OUTCOME_CONTINUE = 0  # a direction was returned
OUTCOME_FINISHED = 1  # the run is over (back at the start, or at the goal after a speed run)
OUTCOME_FAILED = 2  # the run cannot go on; fail_reason says why

FAIL_NONE = 0
FAIL_GOAL_UNREACHABLE = 1  # the known walls cut every way to the target
FAIL_MAZE_EXHAUSTED = 2  # DFS saw every reachable cell without finding the target
FAIL_NO_WAY_HOME = 3  # no known way back to the start
FAIL_STUCK = 4  # a motion made no progress (set by the controller)
FAIL_LOST = 5  # the planned move goes through a wall the robot just sensed (set by the controller)

_RUN_PHASE = ENUM_BY_NAME["RunPhase"]
RUN_PHASE_NONE = _RUN_PHASE.value("NONE")
RUN_PHASE_SEARCH = _RUN_PHASE.value("SEARCH")
RUN_PHASE_EXPLORE = _RUN_PHASE.value("EXPLORE")
RUN_PHASE_RETURN = _RUN_PHASE.value("RETURN")
RUN_PHASE_SPEED_RUN = _RUN_PHASE.value("SPEED_RUN")
RUN_PHASE_FINISHED = _RUN_PHASE.value("FINISHED")

# RunPhase of each strategy Phase (SEARCH, EXPLORE, RETURN, SPEED_RUN, DONE), indexed by Phase
STRATEGY_TO_RUN_PHASE = (RUN_PHASE_SEARCH, RUN_PHASE_EXPLORE, RUN_PHASE_RETURN,
                         RUN_PHASE_SPEED_RUN, RUN_PHASE_FINISHED)

START_X = 0
START_Y = 0
START_HEADING = 0


class Navigator:
    def __init__(self, width: int, height: int, goal_indices) -> None:
        self.width = width
        self.height = height
        self.cell_count = width * height
        self.goal_indices = list(goal_indices)
        self.strategy = ContestStrategy(width, height, START_X, START_Y, self.goal_indices)
        self.known_map: KnownMap = self.strategy.known_map
        self.home_flood = FloodFill(width, height)
        self.speed_flood = FloodFill(width, height)
        self.mode = RUN_NONE
        self.explored = False  # a run reached its target: a speed run is possible
        self.explored_goal_indices = list(self.goal_indices)
        self.home_flood_stale = True
        # the speed run's moves (fixed arrays in C++: at most one move per cell)
        self.move_direction = [0] * self.cell_count
        self.move_cells = [0] * self.cell_count
        self.move_count = 0
        self.move_next = 0
        self.speed_path_cells = 0
        self._clear_flags()
        self.strategy.flood.flood(self.known_map, self.goal_indices)  # a meaningful c.flood at boot

    def _clear_flags(self) -> None:
        self.goal_reached_now = False
        self.phase_changed_now = False
        self.backtracked_now = False
        self.proven_length = -1
        self.outcome = OUTCOME_CONTINUE
        self.fail_reason = FAIL_NONE

    # -- runs -------------------------------------------------------------------------------------
    def begin_strategy(self, algorithm: int, goal_indices, explore: bool) -> None:
        old_cells = self.known_map.cells
        self.goal_indices = list(goal_indices)
        self.strategy = ContestStrategy(self.width, self.height, START_X, START_Y,
                                        self.goal_indices, algorithm, explore, START_HEADING)
        self.strategy.known_map.cells[:] = old_cells  # the map learned so far is kept
        self.known_map = self.strategy.known_map
        self.mode = RUN_STRATEGY
        self._clear_flags()

    def begin_return(self) -> None:
        self.mode = RUN_RETURN
        self.home_flood_stale = True
        self._clear_flags()

    def begin_speed_run(self, x: int, y: int, heading: int) -> bool:
        """Plan the speed run from (x, y) over known-open sides; False if there is none."""
        if not self.explored:
            return False
        self.speed_flood.flood(self.known_map, self.explored_goal_indices, True)
        directions = speed_run_path(self.known_map, self.speed_flood.dist, x, y, heading)
        if not directions:
            return False
        self.move_count = 0
        for direction in directions:
            if self.move_count > 0 and self.move_direction[self.move_count - 1] == direction:
                self.move_cells[self.move_count - 1] += 1
            else:
                self.move_direction[self.move_count] = direction
                self.move_cells[self.move_count] = 1
                self.move_count += 1
        self.move_next = 0
        self.speed_path_cells = len(directions)
        self.mode = RUN_SPEED
        self._clear_flags()
        return True

    def end_run(self) -> None:
        self.mode = RUN_NONE

    def reset_map(self) -> None:
        self.known_map.reset()
        self.explored = False
        self.strategy.flood.flood(self.known_map, self.goal_indices)

    # -- one cell centre ----------------------------------------------------------------------------
    def phase(self) -> int:
        if self.mode == RUN_STRATEGY:
            return STRATEGY_TO_RUN_PHASE[int(self.strategy.phase)]
        if self.mode == RUN_RETURN:
            return RUN_PHASE_RETURN
        if self.mode == RUN_SPEED:
            return RUN_PHASE_SPEED_RUN
        return RUN_PHASE_NONE

    def step(self, x: int, y: int, heading: int, seen_mask: int, walls_mask: int) -> int:
        self._clear_flags()
        if self.mode == RUN_STRATEGY:
            return self._strategy_step(x, y, heading, seen_mask, walls_mask)
        if self.mode == RUN_RETURN:
            return self._return_step(x, y, heading, seen_mask, walls_mask)
        return DIRECTION_NONE

    def _strategy_step(self, x, y, heading, seen_mask, walls_mask) -> int:
        strategy = self.strategy
        phase_before = strategy.phase
        reached_before = strategy.reached_goal
        proven_before = strategy.proven
        direction = strategy.step(x, y, heading, seen_mask, walls_mask)
        phase_after = strategy.phase
        self.phase_changed_now = phase_after != phase_before
        if strategy.dfs is not None and strategy.dfs.state == DfsState.DFS_BACKTRACK_TURN:
            self.backtracked_now = True
        if strategy.reached_goal and not reached_before:
            self.goal_reached_now = True
            self.explored = True
            self.explored_goal_indices = list(self.goal_indices)
        if strategy.proven and not proven_before:
            self.proven_length = self.shortest_known_path_cells()
        if phase_after in (Phase.SPEED_RUN, Phase.DONE):
            at_start = x == START_X and y == START_Y
            if strategy.reached_goal and at_start:
                self.outcome = OUTCOME_FINISHED
            else:
                self.outcome = OUTCOME_FAILED
                self.fail_reason = FAIL_MAZE_EXHAUSTED if strategy.algorithm == ALGORITHM_DFS \
                    and not strategy.reached_goal else FAIL_NO_WAY_HOME
            return DIRECTION_NONE
        if phase_after == Phase.RETURN and not strategy.reached_goal:
            self.outcome = OUTCOME_FAILED  # flood fill found the target walled off
            self.fail_reason = FAIL_GOAL_UNREACHABLE
            return DIRECTION_NONE
        if direction == DIRECTION_NONE:
            self.outcome = OUTCOME_FAILED
            self.fail_reason = FAIL_GOAL_UNREACHABLE
        return direction

    def _return_step(self, x, y, heading, seen_mask, walls_mask) -> int:
        changed, new_wall = self.known_map.record_walls(x, y, seen_mask, walls_mask)
        if new_wall:
            self.home_flood_stale = True
        if x == START_X and y == START_Y:
            self.outcome = OUTCOME_FINISHED
            return DIRECTION_NONE
        if self.home_flood_stale:
            self.home_flood.flood(self.known_map, [START_Y * self.width + START_X])
            self.home_flood_stale = False
        direction = choose_next_direction(self.known_map, self.home_flood.dist, x, y, heading)
        if direction == DIRECTION_NONE:
            self.outcome = OUTCOME_FAILED
            self.fail_reason = FAIL_NO_WAY_HOME
        return direction

    def next_speed_move(self) -> tuple[int, int]:
        """(direction, cells) of the next straight of the speed run, or (DIRECTION_NONE, 0)."""
        if self.move_next >= self.move_count:
            return DIRECTION_NONE, 0
        i = self.move_next
        self.move_next += 1
        return self.move_direction[i], self.move_cells[i]

    # -- for the host ---------------------------------------------------------------------------------
    def shortest_known_path_cells(self) -> int:
        """Length of the shortest start-goal path over known-open sides (-1: none)."""
        self.speed_flood.flood(self.known_map, self.goal_indices, True)
        value = self.speed_flood.dist[START_Y * self.width + START_X]
        return -1 if value == self.speed_flood.unreachable else value

    def flood_distances(self) -> list[int]:
        if self.mode == RUN_RETURN:
            return self.home_flood.dist
        if self.mode == RUN_SPEED:
            return self.speed_flood.dist
        return self.strategy.flood.dist

    def flood_count(self) -> int:
        return (self.strategy.flood.flood_count + self.home_flood.flood_count
                + self.speed_flood.flood_count)

    def planned_path(self, x: int, y: int, heading: int) -> list[tuple[int, int]]:
        """The cells the planner intends to visit from (x, y), (x, y) first."""
        path = [(x, y)]
        if self.mode == RUN_SPEED:
            for i in range(self.move_next, self.move_count):
                for _ in range(self.move_cells[i]):
                    x, y = x + DX[self.move_direction[i]], y + DY[self.move_direction[i]]
                    path.append((x, y))
            return path
        strategy = self.strategy
        if self.mode == RUN_STRATEGY and strategy.dfs is not None:
            if strategy.phase == Phase.SEARCH:
                return path  # DFS decides one cell at a time
            if strategy.phase == Phase.RETURN and not strategy.explore:
                dfs = strategy.dfs  # returning along the stack, top first
                for i in range(dfs.depth - 1, -1, -1):
                    path.append((dfs.stack_x[i], dfs.stack_y[i]))
                return path
        dist = self.flood_distances()
        for _ in range(self.cell_count):
            if dist[y * self.width + x] == 0:
                break
            heading = choose_next_direction(self.known_map, dist, x, y, heading)
            if heading == DIRECTION_NONE:
                break
            x, y = x + DX[heading], y + DY[heading]
            path.append((x, y))
        return path
