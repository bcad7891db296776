"""`gs maze`: generate, show, list and check mazes (files or built-in names)."""
from __future__ import annotations

import sys
from pathlib import Path

from emulator.maze import (
    FORMATS, MazeError, contest_problems, generate_maze, load_maze, maze_bytes,
)
from emulator.maze.library import named_mazes
from emulator.maze.validate import shortest_path_cells


def register(subparsers) -> None:
    parser = subparsers.add_parser("maze", help="generate, show, list and check mazes")
    actions = parser.add_subparsers(dest="maze_action", metavar="ACTION", required=True)

    generate = actions.add_parser("generate", help="write a random valid contest maze")
    generate.add_argument("--size", type=int, default=16, help="cells per side (4..32, default 16)")
    generate.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    generate.add_argument("--output", "-o", metavar="FILE", help="write here instead of stdout")
    generate.add_argument("--format", choices=FORMATS, default="text")
    generate.set_defaults(func=run_generate)

    show = actions.add_parser("show", help="print a maze file or built-in maze")
    show.add_argument("maze", metavar="FILE|NAME")
    show.add_argument("--format", choices=FORMATS, default="text")
    show.set_defaults(func=run_show)

    listing = actions.add_parser("list", help="list the built-in and corpus mazes")
    listing.set_defaults(func=run_list)

    check = actions.add_parser("check", help="read mazes and report problems")
    check.add_argument("mazes", nargs="+", metavar="FILE|NAME")
    check.add_argument("--contest", action="store_true",
                       help="also check the contest rules (start, goal entrance, loops)")
    check.set_defaults(func=run_check)


def _load(spec: str):
    from groundstation.cli import UserError
    try:
        return load_maze(spec)
    except (MazeError, OSError) as error:
        raise UserError(str(error)) from None


def _write(data: bytes, output: str | None) -> None:
    if output:
        Path(output).write_bytes(data)
    else:
        sys.stdout.buffer.write(data)
        sys.stdout.flush()


def run_generate(args) -> int:
    from groundstation.cli import UserError
    try:
        maze = generate_maze(args.size, args.seed)
    except ValueError as error:
        raise UserError(str(error)) from None
    try:
        data = maze_bytes(maze, args.format)
    except ValueError as error:
        raise UserError(str(error)) from None
    for problem in contest_problems(maze):  # only tiny mazes cannot keep every rule
        print(f"gs maze generate: warning: {problem}", file=sys.stderr)
    _write(data, args.output)
    return 0


def run_show(args) -> int:
    from groundstation.cli import UserError
    try:
        data = maze_bytes(_load(args.maze), args.format)
    except ValueError as error:
        raise UserError(str(error)) from None
    _write(data, None)
    return 0


def run_list(args) -> int:
    for name in named_mazes():
        maze = load_maze(name)
        print(f"{name:24} {maze.width}x{maze.height}  shortest path {shortest_path_cells(maze)} "
              "cells")
    return 0


def run_check(args) -> int:
    failures = 0
    for spec in args.mazes:
        try:
            maze = load_maze(spec)
        except (MazeError, OSError) as error:
            print(f"{spec}: ERROR: {error}")
            failures += 1
            continue
        problems = contest_problems(maze) if args.contest else []
        moves = shortest_path_cells(maze)
        if moves is None:
            problems.insert(0, "the goal cannot be reached from the start")
        problems = list(dict.fromkeys(problems))
        status = "ok" if not problems else "; ".join(problems)
        print(f"{spec}: {maze.width}x{maze.height}, shortest path {moves}: {status}")
        failures += bool(problems)
    return 1 if failures else 0
