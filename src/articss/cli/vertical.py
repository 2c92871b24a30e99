"""Vertical-model commands of the CLI: ``articss dropouts`` and ``articss ride``.

``articss modes --vertical`` lives in :mod:`articss.cli.lateral` (one mode type,
:class:`articss.stability.modal.Mode`, gives both models the same rows). JSON keys are a contract.
"""

from __future__ import annotations

from .common import (
    BAND_MAX_HZ,
    DENSE_MAX_CARS,
    TRACKS,
    add_common_options,
    band_arg,
    consist_from_args,
    emit,
    float_arg,
    int_arg,
    point_from_args,
    speed_arg,
)

__all__ = ["register", "cmd_dropouts", "cmd_ride"]


#: The ISO 2631-1 Wk band (Hz): the weighted value is always over this band.
WK_BAND_HZ = (0.5, 80.0)


def _hz_list(values) -> str:
    return ", ".join(f"{x:.2f}" for x in sorted(values)) + " Hz" if values else "none"


def cmd_dropouts(args) -> None:
    """``articss dropouts``: transfer-function dropout frequencies of every car.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of the ``dropouts`` subcommand.
    """
    from ..checks import KMH
    from ..ride.dropouts import dropout_frequencies

    consist = consist_from_args(args)
    table = dropout_frequencies(consist, args.speed_kmh * KMH, n_max=args.n_max,
                                f_max=args.fmax)
    obj = {str(k): {"bounce_hz": v["bounce_hz"], "pitch_hz": v["pitch_hz"]}
           for k, v in table.items()}
    lines = [f"dropout frequencies (eq. 3-28/3-29) at {args.speed_kmh:g} km/h, "
             f"{consist.describe()}, n = 1..{args.n_max}, up to {args.fmax:g} Hz, sorted"]
    # Cars with identical lists (the inner cars) share one entry.
    groups: list[list] = []
    for k, v in table.items():
        key = (tuple(v["bounce_hz"]), tuple(v["pitch_hz"]))
        if groups and groups[-1][1] == key:
            groups[-1][0].append(k)
        else:
            groups.append([[k], key])
    for cars, (b, p) in groups:
        name = f"car {cars[0]}" if len(cars) == 1 else f"cars {cars[0]}-{cars[-1]}"
        lines.append(f"{name:>10}: bounce {_hz_list(b)}")
        lines.append(f"{'':>10}  pitch  {_hz_list(p)}")
    emit(args, obj, "\n".join(lines))


def cmd_ride(args) -> None:
    """``articss ride``: vertical RMS accelerations on a track class.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of the ``ride`` subcommand.
    """
    import numpy as np

    from ..checks import KMH
    from ..ride.response import response_psd
    from ..ride.track import track_spectrum
    from ..ride.weighting import weighted_rms

    lo, hi = band_arg(args.band)
    if getattr(args, "lateral", False):
        from .comfort import lateral_ride

        return lateral_ride(args, lo, hi)
    spectrum = track_spectrum(args.track)
    model = point_from_args(args).model("vertical")
    consist = model.consist
    v = args.speed_kmh * KMH
    cars = [c.name for c in consist.cars]
    joints = [j.name for j in consist.joints]
    outs = ([f"{c}.z_acc" for c in cars] + [f"{c}.pitch_acc" for c in cars]
            + [f"{j}.z_acc" for j in joints])
    fmax = max(hi, WK_BAND_HZ[1])
    # At least 0.01 Hz resolution (and 8001 points) over the grid.
    n = int(max(8001, min(50001, fmax / 0.01 + 1)))
    f = np.linspace(0.0, fmax, n)
    psd = response_psd(model, v, spectrum, f, outs)
    band_rms = psd.rms((lo, hi))
    data = dict(zip(psd.outputs, psd.psd, strict=True))
    wk = {c: float(weighted_rms(f, data[f"{c}.z_acc"], "Wk", band=WK_BAND_HZ)) for c in cars}
    obj = {
        "speed_kmh": args.speed_kmh,
        "track": args.track,
        "band_hz": [lo, hi],
        "bounce_rms_m_s2": {c: band_rms[f"{c}.z_acc"] for c in cars},
        "pitch_rms_rad_s2": {c: band_rms[f"{c}.pitch_acc"] for c in cars},
        "joint_rms_m_s2": {j: band_rms[f"{j}.z_acc"] for j in joints},
        "iso_wk_rms_m_s2": wk,
        "iso_weighting": "ISO 2631-1:1997 Wk, 0.5-80 Hz, car body cg bounce",
        "iso_wk_band_hz": list(WK_BAND_HZ),
        "consist": consist.describe(),
    }
    lines = [f"RMS accelerations, {args.track} track, {args.speed_kmh:g} km/h, "
             f"{consist.describe()}",
             f"bounce and pitch over {lo:g}-{hi:g} Hz (--band); Wk-weighted bounce over the "
             f"ISO 2631-1 band {WK_BAND_HZ[0]:g}-{WK_BAND_HZ[1]:g} Hz, whatever --band",
             f"{'car':>8} {'bounce (m/s2)':>14} {'pitch (rad/s2)':>15} "
             f"{'Wk 0.5-80 Hz (m/s2)':>20}"]
    for c in cars:
        lines.append(f"{c:>8} {obj['bounce_rms_m_s2'][c]:14.4g} "
                     f"{obj['pitch_rms_rad_s2'][c]:15.4g} {wk[c]:20.4g}")
    lines.append(f"{'joint':>8} {'bounce (m/s2)':>14}")
    for j in joints:
        lines.append(f"{j:>8} {obj['joint_rms_m_s2'][j]:14.4g}")
    emit(args, obj, "\n".join(lines))


def register(subparsers) -> None:
    """Add the ``dropouts`` and ``ride`` subcommands.

    Parameters
    ----------
    subparsers : object
        What ``argparse.ArgumentParser.add_subparsers`` returned.
    """
    p = subparsers.add_parser("dropouts", help="transfer-function dropout frequencies of every car",
                              description="Dropout frequencies (eq. 3-28/3-29) of car bounce "
                              "and pitch.")
    add_common_options(p)
    p.add_argument("--speed-kmh", type=speed_arg, default=300.0, metavar="KMH",
                   help="speed, km/h, in (0, 2000]")
    p.add_argument("--n-max", type=int_arg(1, 1000), default=6, metavar="N",
                   help="largest multiple n, 1..1000")
    p.add_argument("--fmax", type=float_arg(0, 1e4, lo_open=True, unit="Hz"), default=50.0,
                   metavar="HZ", help="highest frequency listed, Hz, in (0, 10000]")
    p.set_defaults(func=cmd_dropouts)

    p = subparsers.add_parser("ride", help="vertical (or, --lateral, lateral) RMS accelerations "
                              "on a track class",
                              description="RMS accelerations of car bodies and joints on a "
                              "random track (vertical model; --lateral: lateral floor "
                              "accelerations on alignment and cross-level).")
    add_common_options(p, max_cars=DENSE_MAX_CARS)
    p.add_argument("--speed-kmh", type=speed_arg, default=300.0, metavar="KMH",
                   help="speed, km/h, in (0, 2000]")
    p.add_argument("--track", default="seed6", choices=TRACKS, metavar="CLASS",
                   help="track class: " + ", ".join(TRACKS))
    p.add_argument("--band", default="0,50", metavar="FMIN,FMAX",
                   help=f"frequency band of the bounce and pitch RMS, Hz, 0 <= FMIN < FMAX <= "
                        f"{BAND_MAX_HZ:g} (the Wk value is always over 0.5-80 Hz)")
    p.add_argument("--lateral", action="store_true",
                   help="lateral floor accelerations on alignment and cross-level instead")
    p.set_defaults(func=cmd_ride)


def vertical_mode_rows(table) -> list[dict]:
    """JSON rows of a modal result (kept from ``articss.cli_vertical`` for one release).

    Parameters
    ----------
    table : articss.stability.ModalResult
        Modes of a vertical model.

    Returns
    -------
    list of dict
        ``table.to_list()`` (:meth:`articss.stability.ModalResult.to_list`), which to call
        instead.
    """
    return table.to_list()
