"""Ride-comfort commands of the CLI: ``articss comfort`` and ``articss ride --lateral``.

``articss comfort`` gives the EN 12299 mean comfort index N_MV (standard method) per car from
the lateral and vertical models together (the longitudinal axis is taken as 0, so N_MV is a
lower bound), with the Sperling indices. ``articss ride --lateral`` (registered by
:mod:`articss.cli.vertical`, computed here) gives the lateral floor accelerations on the
track's alignment and cross-level spectra. JSON keys are a contract.
"""

from __future__ import annotations

from .common import (
    BAND_MAX_HZ,
    DENSE_MAX_CARS,
    TRACKS,
    add_common_options,
    band_arg,
    emit,
    float_arg,
    int_arg,
    point_from_args,
    speed_arg,
)

__all__ = ["register", "cmd_comfort", "lateral_ride", "LATERAL_TRACKS"]

#: Tracks with vertical, alignment and cross-level spectra.
LATERAL_TRACKS = ("fra1", "fra2", "fra3", "fra4", "fra5", "fra6", "erri-low", "erri-high")


def lateral_ride(args, lo: float, hi: float) -> None:
    """``articss ride --lateral``: lateral floor accelerations on alignment and cross-level.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of the ``ride`` subcommand.
    lo, hi : float
        The checked ``--band`` (Hz) of the unweighted RMS.
    """
    import numpy as np

    from ..checks import KMH
    from ..ride.comfort import lateral_spectra
    from ..ride.response import response_psd
    from ..ride.weighting import iso2631_reduced_comfort, weighted_rms

    spectra = lateral_spectra(args.track)
    model = point_from_args(args).model()
    consist = model.consist
    v = args.speed_kmh * KMH
    cars = [c.name for c in consist.cars]
    outs = [f"{c}.floor_y_acc" for c in cars]
    f = np.linspace(0.0, max(hi, 100.0), 10001)
    psd = response_psd(model, v, spectra, f, outs)
    band_rms = psd.rms((lo, hi))
    wd = psd.weighted_rms("Wd", (0.5, 80.0))
    sp = psd.sperling("lateral")
    parts = {}
    for sig, contrib in zip(psd.signals, psd.contributions, strict=True):
        vals = np.atleast_1d(weighted_rms(f, contrib, "Wd", (0.5, 80.0)))
        parts[sig] = dict(zip(cars, vals.tolist(), strict=True))
    third = psd.third_octave(1.0, 80.0)
    limit = iso2631_reduced_comfort(third.bands.nominal, "lateral")
    obj = {
        "speed_kmh": args.speed_kmh,
        "track": args.track,
        "band_hz": [lo, hi],
        "y_acc_rms_m_s2": {c: band_rms[o] for c, o in zip(cars, outs, strict=True)},
        "y_acc_wd_rms_m_s2": {c: wd[o] for c, o in zip(cars, outs, strict=True)},
        "y_acc_wd_rms_by_signal_m_s2": parts,
        "sperling_lateral": {c: sp[o] for c, o in zip(cars, outs, strict=True)},
        "third_octave": {
            "centre_hz": third.bands.nominal.tolist(),
            "rms_m_s2": {c: third.rms[i].tolist() for i, c in enumerate(cars)},
            "iso_reduced_comfort_1h_m_s2": np.asarray(limit).tolist(),
            "exceeds_boundary": {c: bool(np.any(third.rms[i] > limit))
                                 for i, c in enumerate(cars)},
        },
        "output": "carK.floor_y_acc (car-body floor at the car centre, lateral)",
        "iso_weighting": "ISO 2631-1:1997 Wd, 0.5-80 Hz, car floor centre lateral",
        "signals": list(psd.signals),
        "assumption": "alignment and cross-level taken as uncorrelated: their PSDs add",
    }
    lines = [f"lateral floor accelerations, {args.track} track (alignment + cross-level, "
             f"uncorrelated), {args.speed_kmh:g} km/h",
             f"{'car':>8} {f'{lo:g}-{hi:g} Hz m/s2':>16} {'Wd m/s2':>9} {'Sperling':>9}"]
    for c in cars:
        lines.append(f"{c:>8} {obj['y_acc_rms_m_s2'][c]:16.4f} {wd[f'{c}.floor_y_acc']:9.4f} "
                     f"{obj['sperling_lateral'][c]:9.3f}")
    emit(args, obj, "\n".join(lines))


def cmd_comfort(args) -> None:
    """``articss comfort``: EN 12299 mean comfort index N_MV per car (lower bound).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of the ``comfort`` subcommand.
    """
    from ..checks import KMH
    from ..ride.comfort import lateral_spectra, mean_comfort
    from ..ride.response import rms
    from ..ride.track import track_spectrum

    lo, hi = band_arg(args.band)
    vert = track_spectrum(args.track)
    lat_spec = lateral_spectra(args.track)
    point = point_from_args(args)
    lat, vm = point.model(), point.model("vertical")
    v = args.speed_kmh * KMH
    res = mean_comfort(lat, vm, v, {"vertical": vert, "lateral": lat_spec},
                       duration=args.duration, seed=args.seed)
    cars = list(res.cars)
    ry = rms(lat, v, lat_spec, [f"{c}.floor_y_acc" for c in cars], (lo, hi))
    rz = rms(vm, v, vert, [f"{c}.z_acc" for c in cars], (lo, hi))
    obj = res.to_dict()
    obj["track"] = args.track
    obj["speed_kmh"] = args.speed_kmh
    obj["band_hz"] = [lo, hi]
    obj["y_acc_rms_m_s2"] = {c: ry[f"{c}.floor_y_acc"] for c in cars}
    obj["z_acc_rms_m_s2"] = {c: rz[f"{c}.z_acc"] for c in cars}
    val = res.values
    lines = [f"EN 12299 mean comfort N_MV (standard method), {args.track} track, "
             f"{args.speed_kmh:g} km/h, {args.duration:g} s, seed {args.seed}",
             f"  longitudinal: {obj['longitudinal']}",
             f"{'car':>8} {'a_yP95':>8} {'a_zP95':>8} {'N_MV':>6} {'spectral':>9} "
             f"{'W_y':>6} {'W_z':>6}  rating"]
    for c in cars:
        lines.append(f"{c:>8} {val['a_yp95_m_s2'][c]:8.4f} {val['a_zp95_m_s2'][c]:8.4f} "
                     f"{val['nmv'][c]:6.2f} {val['nmv_spectral_p95'][c]:9.2f} "
                     f"{val['sperling_lateral'][c]:6.2f} {val['sperling_vertical'][c]:6.2f}  "
                     f"{res.ratings['nmv'][c]}")
    lines.append("  a_P95 in m/s2 (Wd lateral, Wb vertical); 'spectral': N_MV from the "
                 "Gaussian estimate of a_P95")
    emit(args, obj, "\n".join(lines))


def register(subparsers) -> None:
    """Add the ``comfort`` subcommand.

    Parameters
    ----------
    subparsers : object
        What ``argparse.ArgumentParser.add_subparsers`` returned.
    """
    p = subparsers.add_parser("comfort", help="EN 12299 mean comfort index N_MV per car "
                              "(lateral and vertical; lower bound, no longitudinal axis)")
    add_common_options(p, max_cars=DENSE_MAX_CARS)
    p.add_argument("--speed-kmh", type=speed_arg, default=300.0, metavar="KMH",
                   help="speed, km/h, in (0, 2000]")
    p.add_argument("--track", default="erri-low", metavar="CLASS", choices=TRACKS,
                   help="track with vertical, alignment and cross-level spectra: "
                        + ", ".join(LATERAL_TRACKS) + " (default erri-low)")
    p.add_argument("--band", default="0,50", metavar="FMIN,FMAX",
                   help=f"band of the unweighted RMS, Hz, 0 <= FMIN < FMAX <= {BAND_MAX_HZ:g} "
                        "(the weighted values are over 0.5-80 Hz)")
    p.add_argument("--duration", type=float_arg(5.0, 3600.0, unit="s"), default=300.0,
                   metavar="S", help="simulated record, s, 5..3600 (EN 12299: 300 = 60 "
                                     "windows of 5 s)")
    p.add_argument("--seed", type=int_arg(0, 2**31 - 1), default=1, metavar="N",
                   help="random seed of the track profiles, 0..2^31-1")
    p.set_defaults(func=cmd_comfort)
