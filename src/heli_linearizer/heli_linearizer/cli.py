"""``heli``: the suite's command-line tool (ROS-free except ``heli run``).

    heli trim [--params SET] [--u U --v V --w W | --speed V --climb DEG --sideslip DEG
              --turn-rate DEG/S] [--json]
    heli paper-report [--params SET] [--out FILE]
    heli params [--params SET]
    heli bench [--json]
    heli run PACKAGE EXECUTABLE [ARGS...]

Inside, everything is SI and radians; the angle options of ``heli trim`` take degrees.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


def _condition(args):
    from heli_dynamics.condition import FlightCondition
    body = any(value is not None for value in (args.u, args.v, args.w))
    steady = any(value is not None for value in (args.speed, args.climb, args.sideslip,
                                                  args.turn_rate))
    if body and steady:
        raise ValueError('give either --u/--v/--w or --speed/--climb/--sideslip/--turn-rate, not both')
    if body:
        return FlightCondition.body_velocity(args.u or 0.0, args.v or 0.0, args.w or 0.0)
    if steady:
        return FlightCondition.steady(args.speed or 0.0, math.radians(args.climb or 0.0),
                                      math.radians(args.sideslip or 0.0),
                                      math.radians(args.turn_rate or 0.0))
    return FlightCondition.hover()


def _print_trim(record: dict) -> None:
    print(record['message'])
    if not record['ok'] and record['T_MR'] is None:
        return
    rows = [('T_MR', 'N'), ('C_T_MR', ''), ('Q_MR', 'N m'), ('C_Q_MR', ''), ('w_i_MR', 'm/s'),
            ('T_TR', 'N'), ('C_T_TR', ''), ('Q_TR', 'N m'), ('C_Q_TR', ''), ('v_i_TR', 'm/s')]
    for key, unit in rows:
        print(f'  {key:<11}{record[key]:>12.6g} {unit}')
    for key in ('theta0_MR', 'theta0_TR', 'delta_coll', 'delta_ped', 'delta_lat', 'delta_long',
                'a1s', 'b1s', 'phi', 'theta'):
        print(f'  {key:<11}{record[key]:>12.6g} rad  ({math.degrees(record[key]):.4f} deg)')
    for key in ('u', 'v', 'w'):
        print(f'  {key:<11}{record[key]:>12.6g} m/s')
    for key in ('p', 'q', 'r'):
        print(f'  {key:<11}{record[key]:>12.6g} rad/s')
    worst = max(abs(value) for value in record['residuals'].values() if value is not None)
    print(f'  largest residual {worst:.2e}')


def cmd_trim(args) -> int:
    """Trim at the requested condition and print it (human or JSON)."""
    from heli_dynamics.model import XCellModel
    from heli_dynamics.params import load_params
    from heli_dynamics.report import trim_record
    from heli_dynamics.trim import find_trim
    condition = _condition(args)
    record = trim_record(find_trim(XCellModel(load_params(args.params)), condition))
    record['params'] = args.params
    if args.json:
        print(json.dumps(record, indent=2))
    else:
        _print_trim(record)
    return EXIT_OK if record['ok'] else EXIT_FAILED


def cmd_paper_report(args) -> int:
    """Regenerate the paper-comparison report."""
    from heli_dynamics.paper_comparison import markdown
    text = markdown(args.params)
    if args.out == '-':
        print(text)
    else:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(text + '\n')
        print(f'wrote {args.out}')
    return EXIT_OK


def cmd_params(args) -> int:
    """Print a parameter set with units and sources."""
    from heli_dynamics.params import describe_params
    table = describe_params(args.params)
    print(f'parameter set {table["name"]}')
    for key, entry in table['parameters'].items():
        print(f'  {key:<13}{entry["value"]:>10.6g} {entry["unit"]:<8} {entry["source"]}')
    for key, value in table['options'].items():
        print(f'  option {key} = {value}')
    return EXIT_OK


def cmd_bench(args) -> int:
    """Time the model's derivative evaluation and the hover trim."""
    from heli_dynamics import bench
    figures = bench.run()
    if args.json:
        print(json.dumps(figures, indent=2))
    else:
        print(f'model derivative (Euler layout)      {figures["model_rhs_us"]:8.1f} us')
        print(f'model derivative (quaternion layout) {figures["model_rhs_quaternion_us"]:8.1f} us')
        print(f'hover trim                           {figures["trim_ms"]:8.2f} ms')
        print(f'(medians of {figures["repeats"]} runs, parameter set {figures["params"]})')
    return EXIT_OK


def cmd_run(args) -> int:
    """Run an executable of a built package, as ``ros2 run`` does on a full install."""
    for prefix in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep):
        exe = Path(prefix) / 'lib' / args.package / args.executable
        if prefix and exe.is_file() and os.access(exe, os.X_OK):
            os.execv(str(exe), [str(exe)] + args.args)
    print(f'heli run: no executable {args.executable!r} in package {args.package!r} '
          '(is the workspace built and sourced?)', file=sys.stderr)
    return EXIT_USAGE


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``heli``."""
    parser = argparse.ArgumentParser(prog='heli', description='X-Cell 60 helicopter suite tool.')
    sub = parser.add_subparsers(dest='command', required=True)

    trim = sub.add_parser('trim', help='trim the model at a flight condition (default: hover)')
    trim.add_argument('--params', default='gavrilets', help='paper, gavrilets or a YAML file')
    for name in ('u', 'v', 'w'):
        trim.add_argument(f'--{name}', type=float, help=f'body {name} velocity [m/s] (eq. 26 form)')
    trim.add_argument('--speed', type=float, help='airspeed [m/s]')
    trim.add_argument('--climb', type=float, help='flight-path angle [deg], > 0 climbing')
    trim.add_argument('--sideslip', type=float, help='sideslip [deg], > 0 air from the right')
    trim.add_argument('--turn-rate', type=float, help='turn rate [deg/s], > 0 turning right')
    trim.add_argument('--json', action='store_true', help='print JSON (SI units, radians)')
    trim.set_defaults(func=cmd_trim)

    report = sub.add_parser('paper-report', help='regenerate the paper comparison report')
    report.add_argument('--params', default='paper')
    report.add_argument('--out', default='docs/paper-comparison.md', help="file, or '-' for stdout")
    report.set_defaults(func=cmd_paper_report)

    params = sub.add_parser('params', help='print a parameter set with units and sources')
    params.add_argument('--params', default='gavrilets')
    params.set_defaults(func=cmd_params)

    bench = sub.add_parser('bench', help='time the model derivative and the hover trim')
    bench.add_argument('--json', action='store_true')
    bench.set_defaults(func=cmd_bench)

    run = sub.add_parser('run', help='run an executable of a built package (like ros2 run)')
    run.add_argument('package')
    run.add_argument('executable')
    run.add_argument('args', nargs=argparse.REMAINDER)
    run.set_defaults(func=cmd_run)
    return parser


def main(argv=None) -> int:
    """Entry point of ``heli``; returns the exit code."""
    from heli_dynamics.params import ParameterError
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (ParameterError, ValueError) as err:
        print(f'heli {args.command}: {err}', file=sys.stderr)
        return EXIT_USAGE


if __name__ == '__main__':
    sys.exit(main())
