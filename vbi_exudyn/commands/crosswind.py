"""``vbi train-crosswind``: wheel unloading of a coach under the lateral gust, and the
characteristic gust force (the force at which dQ/Q0 reaches the EN 14067-6 limit 0.9)."""

from __future__ import annotations

import argparse
import json
import time

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "train-crosswind",
        help="wheel unloading dQ/Q0 of a coach under the lateral gust; characteristic force",
        description="One coach at constant speed (bilateral penalty wheel-rail contact) under "
        "the lateral gust of the vehicle file (rise/hold/fall ramps) at a given height above "
        "the rail. Without --force: the gust force [N] at which the largest wheel unloading "
        "dQ/Q0 = 1 - min Q / Q0 reaches --limit (secant bracketing + regula falsi, to "
        "--tolerance). "
        "With --force: one run. SI units.",
    )
    p.add_argument("--train", default="manchester_coach", help="rail vehicle model or TOML path")
    p.add_argument("--bridge", default="rail_32_40_32",
                   help="bridge model, or 'none' for rigid track (rail_32_40_32)")
    p.add_argument("--height", dest="height_m", type=float, default=None, metavar="M",
                   help="gust height above the rail in m (default: the vehicle file's, 2.8 m)")
    p.add_argument("--limit", type=float, default=0.9,
                   help="wheel-unloading limit dQ/Q0 in (0, 1] (0.9, EN 14067-6)")
    p.add_argument("--force", dest="force_n", type=float, default=None, metavar="N",
                   help="evaluate this gust force in N only")
    p.add_argument("--speed", dest="speed_m_s", type=float, default=None, metavar="M_PER_S",
                   help="speed in m/s (default 200 km/h)")
    p.add_argument("--rise", dest="rise_s", type=float, default=None, metavar="S",
                   help="gust rise time in s (default: the vehicle file's, 0.15 s)")
    p.add_argument("--hold", dest="hold_s", type=float, default=None, metavar="S",
                   help="gust hold time in s (default: the vehicle file's, 0.6 s)")
    p.add_argument("--settle", dest="settle_s", type=float, default=0.5, metavar="S",
                   help="simulated time after the gust in s (0.5)")
    p.add_argument("--tolerance", dest="tolerance_n", type=float, default=500.0, metavar="N",
                   help="force tolerance of the search in N (500)")
    p.add_argument("--time-step", dest="time_step_s", type=float, default=1e-3, metavar="S",
                   help="step in s (1e-3)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_train_crosswind)


def _check(args: argparse.Namespace) -> None:
    from ..errors import require_nonnegative, require_positive, require_range

    if args.force_n is not None:
        require_nonnegative("--force", args.force_n, "N")
    require_range("--limit", args.limit, "-", 0.0, 1.0, open_low=True)
    if args.height_m is not None:
        require_positive("--height", args.height_m, "m")
    if args.speed_m_s is not None:
        require_positive("--speed", args.speed_m_s, "m/s")
    if args.rise_s is not None:
        require_positive("--rise", args.rise_s, "s")
    if args.hold_s is not None:
        require_nonnegative("--hold", args.hold_s, "s")
    require_nonnegative("--settle", args.settle_s, "s")
    require_positive("--tolerance", args.tolerance_n, "N")
    require_positive("--time-step", args.time_step_s, "s")


def _train_crosswind(args: argparse.Namespace) -> int:
    _check(args)
    from ..interaction.crosswind import characteristic_gust_force, wheel_unloading

    bridge = None if str(args.bridge).lower() == "none" else args.bridge
    kw = dict(vehicle=args.train, bridge=bridge, speed_m_s=args.speed_m_s, rise_s=args.rise_s,
              hold_s=args.hold_s, settle_s=args.settle_s, time_step_s=args.time_step_s)
    t0 = time.perf_counter()
    if args.force_n is not None:
        out = wheel_unloading(args.force_n, height_above_rail_m=args.height_m, **kw)
        out["limit"] = args.limit
        out["within_limit"] = bool(out["max_wheel_unloading"] < args.limit)
    else:
        out = characteristic_gust_force(limit=args.limit, height_above_rail_m=args.height_m,
                                        tolerance_n=args.tolerance_n, **kw)
    out["total_wall_s"] = time.perf_counter() - t0
    if args.json:
        print(json.dumps(out))
    else:
        for k, v in out.items():
            print(f"{k:28s} {v:.6g}" if isinstance(v, float) else f"{k:28s} {v}")
    return 0
