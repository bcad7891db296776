"""A maze editor: draw walls with keys or the mouse, set the start and the goal, check, save.

The grid is drawn in the mazefiles text format itself (`o---o`, `|`, `S`, `G`: what you see is
the file that `Save` writes), with the cursor's cell highlighted. Keys: arrows move the cursor;
shift+arrow toggles the wall on that side of the cursor's cell (the neighbour's side too; the
outer border stays closed); Tab goes to the file box and back; `S` makes the cursor's cell the start, `G` adds or removes it from
the goal; `c` checks the maze (`gs maze check`'s checks and the contest rules); `L` loads the map
the robot has learned (sides never seen are open: the status line counts them), `T` the true
maze (emulator, HIL), `N` a new empty maze of the view's size, `O` the maze file (or maze name)
in the box; `ctrl+s` saves to the file named in the box; `t` makes the cursor's cell the exploration's target and closes; `E` puts the maze
in the emulator of `gs emulate` or `gs connect emu://MAZE` (the board reboots in it,
`emulator_maze.py`); Esc closes. A click on a wall segment toggles it, a click in a cell moves the cursor.
"""
from __future__ import annotations

from pathlib import Path

from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.events import Click
from textual.screen import Screen
from textual.widget import Widget
from textual.widgets import Footer, Label

from emulator.maze import contest_problems, maze_bytes
from emulator.maze.model import Direction, Maze
from emulator.maze.text_format import format_text
from emulator.maze.validate import shortest_path_cells, structure_problems
from groundstation.tui.learned_maze import maze_from_view
from groundstation.tui.widgets.estop_input import EstopInput

CELL_COLUMNS = 4          # "o---" per cell in the text format
CELL_ROWS = 2


def toggle_wall(maze: Maze, x: int, y: int, direction: Direction) -> str:
    """Toggle one side of a cell (both cells share it); the outer border cannot be opened."""
    nx, ny = maze.neighbour(x, y, direction)
    if not maze.in_bounds(nx, ny):
        return f"({x},{y}) {direction.name} is the outer wall: it stays closed"
    present = not maze.has_wall(x, y, direction)
    maze.set_wall(x, y, direction, present)
    return f"({x},{y}) {direction.name} wall {'added' if present else 'removed'}"


def check_text(maze: Maze) -> str:
    problems = structure_problems(maze) + contest_problems(maze)
    moves = shortest_path_cells(maze)
    if moves is None:
        problems.insert(0, "the goal cannot be reached from the start")
    problems = list(dict.fromkeys(problems))
    head = f"{maze.width}x{maze.height}, shortest path {moves}"
    return f"{head}: ok" if not problems else f"{head}: " + "; ".join(problems)


class MazeGrid(Widget):
    """The maze as its text file, the cursor's cell highlighted; clicks edit it."""

    DEFAULT_CSS = "MazeGrid { width: auto; height: auto; }"
    can_focus = True          # focused, so that the arrows reach the editor, not the file box

    def __init__(self, editor: "MazeEditorScreen", **kwargs) -> None:
        super().__init__(**kwargs)
        self.editor = editor

    def get_content_width(self, container, viewport) -> int:
        return CELL_COLUMNS * self.editor.maze.width + 1

    def get_content_height(self, container, viewport, width) -> int:
        return CELL_ROWS * self.editor.maze.height + 1

    def render(self) -> Text:
        maze, (cx, cy) = self.editor.maze, self.editor.cursor
        lines = format_text(maze).splitlines()
        cursor_row = CELL_ROWS * (maze.height - 1 - cy) + 1
        text = Text(no_wrap=True)
        for row, line in enumerate(lines):
            if row == cursor_row:
                start = CELL_COLUMNS * cx + 1
                text.append(line[:start])
                text.append(line[start:start + 3], "reverse bold")
                text.append(line[start + 3:])
            else:
                text.append(line)
            text.append("\n")
        return text

    def on_click(self, event: Click) -> None:
        offset = event.get_content_offset(self)
        if offset is not None:
            self.editor.click_at(offset.x, offset.y)


class MazeEditorScreen(Screen):
    DEFAULT_CSS = """
    MazeEditorScreen #editor-body { height: 1fr; }
    MazeEditorScreen #editor-grid-box { width: auto; border: round $primary; padding: 0 1; }
    MazeEditorScreen #editor-side { padding: 0 2; }
    MazeEditorScreen #editor-file { width: 60; }
    """
    BINDINGS = [
        Binding("up", "move(0,1)", "Up", show=False),
        Binding("down", "move(0,-1)", "Down", show=False),
        Binding("left", "move(-1,0)", "Left", show=False),
        Binding("right", "move(1,0)", "Right", show=False),
        Binding("shift+up", "wall('N')", "Wall N"),
        Binding("shift+right", "wall('E')", "Wall E"),
        Binding("shift+down", "wall('S')", "Wall S"),
        Binding("shift+left", "wall('W')", "Wall W"),
        Binding("S", "set_start", "Start"),
        Binding("G", "toggle_goal", "Goal"),
        Binding("c", "check", "Check"),
        Binding("L", "load_learned", "Learned map"),
        Binding("T", "load_true", "True maze"),
        Binding("N", "new_maze", "New", show=False),
        Binding("O", "open_file", "Open"),
        Binding("ctrl+s", "save", "Save"),
        Binding("t", "use_as_target", "Target here"),
        Binding("E", "put_in_emulator", "Into emulator"),
        Binding("escape", "close", "Close"),
    ]

    def __init__(self, maze: Maze | None = None, file_name: str = "maze.txt",
                 message: str = "") -> None:
        super().__init__()
        self.maze = maze or Maze.bordered(16, 16)
        self.cursor = (0, 0)
        self.file_name = file_name
        self.last_message = message

    def compose(self) -> ComposeResult:
        with Horizontal(id="editor-body"):
            with Vertical(id="editor-grid-box"):
                yield MazeGrid(self, id="editor-grid")
            with Vertical(id="editor-side"):
                yield Label("", id="editor-cursor")
                yield Label("file (mazefiles text format):")
                yield EstopInput(value=self.file_name, id="editor-file")
                yield Label("", id="editor-status")
        yield Footer()

    def on_mount(self) -> None:
        self.query_one("#editor-grid-box").border_title = "Maze editor"
        self.query_one(MazeGrid).focus()
        self.show_cursor()
        self.say(self.last_message)

    # -- editing -----------------------------------------------------------------------------

    def say(self, text: str) -> None:
        self.last_message = text
        self.query_one("#editor-status", Label).update(text)

    def redraw(self) -> None:
        self.query_one(MazeGrid).refresh(layout=True)
        self.show_cursor()

    def show_cursor(self) -> None:
        x, y = self.cursor
        marks = (["start"] if (x, y) == tuple(self.maze.start) else []) + \
            (["goal"] if (x, y) in self.maze.goal else [])
        self.query_one("#editor-cursor", Label).update(
            f"cell ({x},{y})" + (f": {', '.join(marks)}" if marks else ""))

    def set_maze(self, maze: Maze, message: str) -> None:
        maze.start_marked = maze.goal_marked = True
        self.maze = maze
        self.cursor = (min(self.cursor[0], maze.width - 1), min(self.cursor[1], maze.height - 1))
        self.redraw()
        self.say(message)

    def action_move(self, dx: int, dy: int) -> None:
        x, y = self.cursor
        self.cursor = (max(0, min(self.maze.width - 1, x + dx)),
                       max(0, min(self.maze.height - 1, y + dy)))
        self.redraw()

    def action_wall(self, side: str) -> None:
        self.say(toggle_wall(self.maze, *self.cursor, Direction[side]))
        self.redraw()

    def action_set_start(self) -> None:
        self.maze.start = self.cursor
        self.maze.start_marked = True
        self.maze.goal = frozenset(self.maze.goal - {self.cursor}) or self.maze.goal
        self.say(f"start ({self.cursor[0]},{self.cursor[1]})")
        self.redraw()

    def action_toggle_goal(self) -> None:
        cell = self.cursor
        if cell == tuple(self.maze.start):
            self.say("the start cannot be in the goal")
            return
        goal = set(self.maze.goal if self.maze.goal_marked else ())
        goal ^= {cell}
        if not goal:
            self.say("the goal needs a cell: add another before removing this one")
            return
        self.maze.goal, self.maze.goal_marked = frozenset(goal), True
        self.say(f"goal: {len(goal)} cells")
        self.redraw()

    def action_check(self) -> None:
        self.say(check_text(self.maze))

    def action_load_learned(self) -> None:
        maze, unknown = maze_from_view(self.app.view)
        self.set_maze(maze, f"the learned map: {unknown} inner sides never seen (open here)")

    def action_load_true(self) -> None:
        true_maze = getattr(self.app.source, "true_maze", None)
        if true_maze is None:
            self.say("no true maze here (it is known for the emulator and HIL runs)")
            return
        self.set_maze(true_maze.copy(), f"the true maze {true_maze.name}")

    def action_new_maze(self) -> None:
        view = self.app.view
        self.set_maze(Maze.bordered(view.width, view.height), "a new empty maze")

    def action_open_file(self) -> None:
        """The maze file (or built-in, corpus or mazefiles: name) in the file box."""
        from emulator.maze import MazeError, load_maze

        name = self.query_one("#editor-file", EstopInput).value.strip()
        try:
            maze = load_maze(str(Path(name).expanduser()) if Path(name).expanduser().is_file()
                             else name)
        except (MazeError, OSError) as error:
            self.say(f"cannot open {name}: {error}")
            return
        self.set_maze(maze, f"opened {maze.name} ({maze.width}x{maze.height})")

    def action_save(self) -> None:
        path = Path(self.query_one("#editor-file", EstopInput).value).expanduser().absolute()
        try:
            path.write_bytes(maze_bytes(self.maze, "text"))
        except OSError as error:
            self.say(f"cannot write {path}: {error.strerror or error}")
            return
        self.say(f"saved to {path} ({check_text(self.maze)})")

    def action_close(self) -> None:
        self.app.pop_screen()

    def action_put_in_emulator(self) -> None:
        from groundstation.tui.emulator_maze import put_maze_in_emulator
        self.say(put_maze_in_emulator(self.app, self.maze.copy()))

    def action_use_as_target(self) -> None:
        """The cursor's cell (picked with the arrows or a click) becomes the exploration's
        target (`e`/`d` on the Run tab), as `t` there would set it."""
        x, y = self.cursor
        view = self.app.view
        if not view.in_maze(x, y):
            self.say(f"({x},{y}) is outside the board's {view.width}x{view.height} maze")
            return
        self.app.pop_screen()
        self.app.set_target((x, y))

    def click_at(self, column: int, row: int) -> None:
        """A click on the grid's text: a wall segment toggles, a cell's inside moves the cursor."""
        maze = self.maze
        x, on_post_column = divmod(column, CELL_COLUMNS)
        boundary, in_cell_row = divmod(row, CELL_ROWS)
        if in_cell_row:                                   # a row of cells
            y = maze.height - 1 - boundary
            if not 0 <= y < maze.height:
                return
            if on_post_column == 0:                       # a vertical wall: west of cell x
                if x < maze.width:
                    self.say(toggle_wall(maze, x, y, Direction.W))
                elif x == maze.width:
                    self.say(toggle_wall(maze, x - 1, y, Direction.E))
            elif x < maze.width:
                self.cursor = (x, y)
        elif on_post_column and x < maze.width:           # a horizontal wall segment
            y_north_of = maze.height - boundary           # the cell above this boundary
            if y_north_of < maze.height:
                self.say(toggle_wall(maze, x, y_north_of, Direction.S))
            else:
                self.say(toggle_wall(maze, x, y_north_of - 1, Direction.N))
        self.redraw()


def open_maze_editor(app) -> MazeEditorScreen:
    """The editor on the true maze when it is known, else on the map learned so far."""
    true_maze = getattr(app.source, "true_maze", None)
    if true_maze is not None:
        maze, message = true_maze.copy(), f"the true maze {true_maze.name}"
    else:
        maze, unknown = maze_from_view(app.view)
        message = f"the learned map: {unknown} inner sides never seen (open here)"
    maze.start_marked = maze.goal_marked = True
    editor = MazeEditorScreen(maze, message=message)
    app.push_screen(editor)
    return editor
