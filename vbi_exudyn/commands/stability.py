"""``vbi train-stability``: linear critical (hunting) speed of a rail coach from eigenvalues."""

from __future__ import annotations

import argparse
import json
import time

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``train-stability`` sub-command."""
    p = sub.add_parser(
        "train-stability",
        help="linear critical (hunting) speed of a rail coach from the eigenvalues",
        description="Linearises the coach on rigid straight track (cone of the equivalent "
        "conicity, linear Kalker creep, Exudyn's ComputeLinearizedSystem) at a sweep of "
        "speeds and finds where the least damped mode becomes unstable (brentq). Prints the "
        "critical speed, the hunting frequency and the kinematic-wavelength check. SI units.",
    )
    p.add_argument("--train", default="manchester_coach", help="rail vehicle model or TOML path")
    p.add_argument("--conicity", type=float, default=None, metavar="X",
                   help="cone conicity [-] (default: equivalent conicity of the track table)")
    p.add_argument("--amplitude", type=float, default=3.0e-3, metavar="M",
                   help="amplitude [m] of the equivalent conicity (3e-3)")
    p.add_argument("--low", type=float, default=30.0, metavar="M_PER_S",
                   help="lowest speed of the sweep [m/s] (30)")
    p.add_argument("--high", type=float, default=150.0, metavar="M_PER_S",
                   help="highest speed of the sweep [m/s] (150)")
    p.add_argument("--step", type=float, default=5.0, metavar="M_PER_S",
                   help="sweep step [m/s] (5)")
    p.add_argument("--tol", type=float, default=0.1, metavar="M_PER_S",
                   help="tolerance of the critical speed [m/s] (0.1)")
    p.add_argument("--linearisation", default="numeric", choices=("numeric", "analytic"),
                   help="Jacobian of the wheel-rail forces: Exudyn's numerical one (exact "
                   "linearisation, default) or the contact's analytic Newton Jacobian")
    p.add_argument("--plot", metavar="FILE", default=None,
                   help="write the root locus (damping ratio vs speed)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_train_stability)


def _train_stability(args: argparse.Namespace) -> int:
    import numpy as np

    from ..errors import InputError, require_positive
    from ..interaction.stability import eigen_critical_speed, plot_root_locus, root_locus

    low = require_positive("--low", args.low, "m/s")
    high = require_positive("--high", args.high, "m/s")
    if high <= low:
        raise InputError(f"--high ({high} m/s) must exceed --low ({low} m/s)")
    require_positive("--amplitude", args.amplitude, "m")
    require_positive("--step", args.step, "m/s")
    require_positive("--tol", args.tol, "m/s")
    if args.conicity is not None:
        require_positive("--conicity", args.conicity, "-")
    t0 = time.perf_counter()
    res = eigen_critical_speed(vehicle=args.train, conicity=args.conicity,
                               amplitude_m=args.amplitude, low_m_s=low, high_m_s=high,
                               step_m_s=args.step, tol_m_s=args.tol,
                               linearisation=args.linearisation)
    if args.plot:
        speeds = np.linspace(low, high, 41)
        ds = root_locus(speeds, vehicle=args.train, conicity=res["conicity"],
                        linearisation=args.linearisation)
        plot_root_locus(ds, args.plot, critical_speed_m_s=res["critical_speed_m_s"])
    res["wall_s"] = time.perf_counter() - t0
    if args.json:
        print(json.dumps(res))
        return 0
    v = res["critical_speed_m_s"]
    if res["status"] != "ok":
        print(f"no critical speed in [{low:g}, {high:g}] m/s: {res['status']}")
        return 0
    print(f"critical speed        {v:.2f} m/s = {3.6 * v:.1f} km/h "
          f"(conicity {res['conicity']:.4f}, {res['linearisation']} linearisation)")
    print(f"hunting frequency     {res['hunting_frequency_hz']:.3f} Hz "
          f"({res['mode_label']}), wavelength {res['wavelength_m']:.2f} m")
    print(f"kinematic check       rigid bogie {res['rigid_bogie_wavelength_m']:.2f} m "
          f"-> {res['rigid_bogie_frequency_hz']:.3f} Hz (ratio "
          f"{res['frequency_over_rigid_bogie']:.3f}); Klingel wheelset "
          f"{res['klingel_wavelength_m']:.2f} m -> {res['klingel_frequency_hz']:.3f} Hz")
    return 0
