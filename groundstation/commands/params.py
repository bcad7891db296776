"""`gs params PORT list|get NAME|set NAME VALUE|save|reset|dump FILE|load FILE`: the board's
parameters.

`set` checks the value against the board's range before sending, reads it back and says why a
set failed; `save` writes the parameters to EEPROM; `reset` restores the defaults (in RAM);
`dump` writes every value to a parameter file (JSON name -> value), `load` sets the values of
one (checked against the schema first, each read back; e.g. `gs tune`'s result).
An `emu://` board ends with the command: `set` and `save` say so (commands/emu_lifetime.py).
"""
from __future__ import annotations

from groundstation.commands.board_session import add_port_arguments, connected_client
from groundstation.commands.emu_lifetime import after_param_set, after_save
from protocol.schema import PARAM_BY_NAME


def register(subparsers) -> None:
    parser = subparsers.add_parser("params", help="list, get, set, save or reset board parameters",
                                   description=__doc__.splitlines()[0])
    add_port_arguments(parser)
    actions = parser.add_subparsers(dest="action", metavar="ACTION", required=True)
    actions.add_parser("list", help="every parameter with value, range, unit and default")
    get = actions.add_parser("get", help="one parameter's value")
    get.add_argument("name")
    put = actions.add_parser("set", help="set a parameter (checked, read back)")
    put.add_argument("name")
    put.add_argument("value")
    actions.add_parser("save", help="write the parameters to the board's EEPROM")
    actions.add_parser("reset", help="every parameter back to its default (RAM; then save)")
    dump = actions.add_parser("dump", help="write every parameter to a file (JSON)")
    dump.add_argument("file")
    load = actions.add_parser("load", help="set the parameters a file names (RAM; then save)")
    load.add_argument("file")
    parser.set_defaults(func=run)


def format_table(table) -> list[str]:
    width = max(len(p.name) for p in table) if table else 4
    lines = []
    for p in table:
        changed = "" if p.value == p.default else f"  (default {p.format_value(p.default)})"
        schema = PARAM_BY_NAME.get(p.name)
        step = f", step {schema.resolution:g}" if schema is not None and schema.frac_bits else ""
        lines.append(f"{p.name:<{width}}  {p.format_value():>10} {p.unit:<8} "
                     f"range {p.range_text()}{step}{changed}")
    return lines


def run(args) -> int:
    with connected_client(args) as client:
        params = client.params
        if args.action == "list":
            print("\n".join(format_table(params.list())))
        elif args.action == "get":
            value = params.get(args.name)
            info = params.info(args.name)
            print(f"{args.name} = {info.format_value(value)}" + (f" {info.unit}" if info.unit else ""))
        elif args.action == "set":
            value = params.set(args.name, args.value)
            info = params.info(args.name)
            print(f"{args.name} = {info.format_value(value)}" + (f" {info.unit}" if info.unit else "")
                  + " " + after_param_set(args.port))
        elif args.action == "save":
            params.save()
            print(after_save(args.port))
        elif args.action == "reset":
            params.reset()
            print("parameters reset to their defaults (in RAM; `save` to keep them)")
        elif args.action == "dump":
            from groundstation.params_file import write_params_file
            table = params.list()
            write_params_file(args.file, {p.name: p.value for p in table})
            print(f"{len(table)} parameters written to {args.file}")
        elif args.action == "load":
            _load(params, args.file)
    return 0


def _load(params, path: str) -> None:
    from groundstation.cli import UserError
    from groundstation.params_file import ParamsFileError, read_params_file

    try:
        values = read_params_file(path)
    except ParamsFileError as error:
        raise UserError(str(error)) from None
    for name, value in values.items():
        info = params.info(name)
        print(f"{name} = {info.format_value(params.set(name, value))}"
              + (f" {info.unit}" if info.unit else ""))
    print(f"{len(values)} parameters loaded from {path} (read back; `gs params PORT save` keeps "
          "them after a reset)")
