"""``walktune params [--json]``: the 194 parameters of the walk procedure.

Prints the table the native core defines (name, kind, unit, bounds, default, meaning): 26 keyframe
parameters, then 168 timing parameters (4 intervals x 21 channels x ease out/in). ``leg_length`` values
are multiples of the skeleton's rest leg length. With --json, one JSON object with the rows.
"""

from .common import CliError, format_table, print_json


def register(subparsers):
    parser = subparsers.add_parser(
        "params",
        prog="walktune params",
        help="list the 194 walk parameters (name, unit, bounds, default)",
        description="List the walk procedure's 194 parameters: 26 keyframe and 168 timing parameters, each "
                    "with its unit, bounds and default. leg_length values are multiples of the skeleton's "
                    "rest leg length.",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    parser.add_argument("--kind", choices=("all", "keyframe", "timing"), default="all",
                        help="only the keyframe or only the timing parameters (default: all)")
    parser.set_defaults(func=run)
    return parser


def rows_of_kind(table, kind):
    if kind not in ("all", "keyframe", "timing"):
        raise CliError("--kind: %r is not one of all, keyframe, timing" % kind)
    return [row for row in table if kind == "all" or row["kind"] == kind]


def run(args):
    from ..native import _native

    table = rows_of_kind(_native.param_table(), args.kind)
    if args.json:
        print_json({
            "parameter_count": _native.PARAM_COUNT,
            "keyframe_parameter_count": _native.KEYFRAME_PARAM_COUNT,
            "timing_parameter_count": _native.TIMING_PARAM_COUNT,
            "channels": list(_native.channel_names()),
            "keys": list(_native.key_names()),
            "parameters": table,
        })
        return 0
    headers = ["#", "name", "kind", "unit", "lower", "upper", "default", "description"]
    rows = [[r["index"], r["name"], r["kind"], r["unit"], "%g" % r["lower"], "%g" % r["upper"],
             "%g" % r["default"], r["description"]] for r in table]
    print(format_table(headers, rows, align=[">", "<", "<", "<", ">", ">", ">", "<"]))
    print()
    print("%d parameters shown (%d keyframe, %d timing in all); leg_length = multiples of the rest leg length"
          % (len(rows), _native.KEYFRAME_PARAM_COUNT, _native.TIMING_PARAM_COUNT))
    return 0
