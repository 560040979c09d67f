"""``vbi train-cross``: rail coaches crossing a bridge (paper section 3.3, Fig. 19)."""

from __future__ import annotations

import argparse
import json
import time

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "train-cross",
        help="rail coaches (FASTSIM wheel-rail contact) crossing a bridge, with a lateral gust",
        description="Coaches of 7 rigid bodies (23 DOF each) at constant speed over a modal "
        "bridge; penalty z(y)/theta(y) constraints from the S1002/UIC60 contact tables, "
        "FASTSIM creep forces with spin. With no options: the paper's scenario (one "
        "manchester_coach at 200 km/h over rail_32_40_32, 98.1 kN gust while on the deck). "
        "SI units; deck deflection positive downward.",
    )
    p.add_argument("--train", default="manchester_coach", help="rail vehicle model or TOML path")
    p.add_argument("--coaches", type=int, default=1, help="number of coaches (1)")
    p.add_argument("--bridge", default="rail_32_40_32",
                   help="bridge model, or 'none' for rigid track")
    p.add_argument("--speed", dest="speed_m_s", type=float, default=None, metavar="M_PER_S",
                   help="speed in m/s (default 200 km/h = 55.56 m/s)")
    p.add_argument("--no-gust", action="store_true", help="no lateral gust")
    p.add_argument("--end-time", type=float, default=3.0, metavar="S",
                   help="simulated time in s (3.0)")
    p.add_argument("--time-step", type=float, default=1e-3, metavar="S", help="step in s (1e-3)")
    p.add_argument("--constraint", default=None, choices=("penalty", "exact", "unilateral"),
                   help="wheel-rail normal contact: bilateral z(y), theta(y) as penalty "
                   "forces (the paper's) or exact constraints, or one-sided per wheel (wheels "
                   "may lift); default: the "
                   "vehicle file's [contact] constraint")
    p.add_argument("--gust-force", type=float, default=None, metavar="N",
                   help="gust force in N (default: the vehicle file's, 98.1 kN)")
    p.add_argument("--gust-height", type=float, default=None, metavar="M",
                   help="height of the gust's point above the rail in m (default: the "
                   "vehicle file's, CG + 1.0 m = 2.8 m)")
    p.add_argument("--compare", default=None, choices=("penalty", "exact", "unilateral"),
                   metavar="CONSTRAINT",
                   help="run the case a second time with this normal contact and overlay it in "
                   "the plot (JSON: under \"compare\")")
    p.add_argument("--plot", metavar="FILE", default=None, help="write the Fig. 19 plot")
    p.add_argument("--out", metavar="FILE.nc", default=None, help="write the Dataset (NetCDF)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_train_cross)


def _vehicle_with_gust(name: str, force_n: float | None, height_m: float | None):  # noqa: ANN202
    """The rail vehicle with the gust's force [N] and height above the rail [m] replaced."""
    from dataclasses import replace

    from ..errors import InputError
    from ..interaction.crosswind import gust_offset_m
    from ..vehicles.rail_vehicle import RailVehicle

    veh = RailVehicle.from_model(name)
    gs = veh.gust
    if force_n is not None:
        if not force_n >= 0.0:
            raise InputError(f"--gust-force must be >= 0 N, got {force_n!r}")
        gs = replace(gs, force_n=float(force_n))
    if height_m is not None:
        if not height_m > 0.0:
            raise InputError(f"--gust-height must be > 0 m above the rail, got {height_m!r}")
        x, y, _ = gs.point_m
        gs = replace(gs, point_m=(x, y, gust_offset_m(veh, float(height_m))[2]))
    return replace(veh, gust=gs)


def _train_cross(args: argparse.Namespace) -> int:
    from ..errors import InputError
    from ..interaction.train import PAPER_SPEED_M_S, paper_scenario, plot_fig19, train_summary

    if args.coaches < 1:
        raise InputError(f"--coaches must be at least 1, got {args.coaches}")
    bridge = None if str(args.bridge).lower() == "none" else args.bridge
    speed = PAPER_SPEED_M_S if args.speed_m_s is None else args.speed_m_s
    veh = _vehicle_with_gust(args.train, args.gust_force, args.gust_height)
    t0 = time.perf_counter()
    ds = paper_scenario(veh, n_coaches=args.coaches, bridge=bridge, speed_m_s=speed,
                        gust=not args.no_gust, end_time_s=args.end_time,
                        time_step_s=args.time_step, constraint=args.constraint)
    summary = train_summary(ds)
    summary["total_wall_s"] = time.perf_counter() - t0
    other = None
    if args.compare:
        other = paper_scenario(veh, n_coaches=args.coaches, bridge=bridge, speed_m_s=speed,
                               gust=not args.no_gust, end_time_s=args.end_time,
                               time_step_s=args.time_step, constraint=args.compare)
    if args.out:
        ds.to_netcdf(args.out, engine="scipy")
    if args.plot:
        labels = None
        if other is not None:
            names = {"penalty": "bilateral z(y), theta(y) (paper)",
                     "exact": "exact z(y), theta(y) constraints",
                     "unilateral": "one-sided per wheel (wheels may lift)"}
            labels = (names[summary["constraint"]], names[args.compare])
        plot_fig19(ds, args.plot, compare=other, labels=labels)
    if other is not None:
        if args.json:
            summary["compare"] = train_summary(other)
        else:
            print(f"compare ({args.compare}): " + json.dumps(train_summary(other)))
    if args.json:
        print(json.dumps(summary))
    else:
        for k, v in summary.items():
            print(f"{k:32s} {v:.6g}" if isinstance(v, float) else f"{k:32s} {v}")
    return 0
