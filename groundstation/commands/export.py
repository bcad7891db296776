"""`gs export FILE --csv DIR`: one CSV per message type (columns: docs/GROUNDSTATION.md)."""
from __future__ import annotations

from groundstation.cli import UserError
from groundstation.link import RecordingError
from groundstation.link.export import export_csv


def register(subparsers) -> None:
    parser = subparsers.add_parser("export", help="export a recording to CSV, one file per message",
                                   description=__doc__.splitlines()[0])
    parser.add_argument("file", metavar="FILE")
    parser.add_argument("--csv", required=True, metavar="DIR", help="directory for the CSV files")
    parser.set_defaults(func=run)


def run(args) -> int:
    try:
        counts = export_csv(args.file, args.csv)
    except RecordingError as error:
        raise UserError(str(error)) from None
    if not counts:
        print(f"{args.file} holds no frames; no CSV written")
        return 0
    for name, rows in sorted(counts.items()):
        target = "(skipped)" if name == "undecodable" else f"{args.csv}/{name.lower()}.csv"
        print(f"{name:<14} {rows:>8} rows  {target}")
    return 0
