"""Shared helpers of the articss benchmarks: timing, machine description, exit codes."""

from __future__ import annotations

import argparse
import os
import platform
import time


def parser(doc: str) -> argparse.ArgumentParser:
    """Command line with ``--quick`` (agreement only, CI-fast)."""
    p = argparse.ArgumentParser(description=doc)
    p.add_argument("--quick", action="store_true",
                   help="check agreement only on small cases; exit 1 on disagreement")
    return p


def timed(fn, *args, repeat: int = 1, **kw):
    """Best wall time (s) of ``repeat`` calls and the last result."""
    best, out = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn(*args, **kw)
        best = min(best, time.perf_counter() - t)
    return best, out


def machine() -> str:
    """One-line machine description: cores, CPU, numpy/scipy versions, BLAS."""
    import numpy as np
    import scipy

    cpu = platform.processor() or "?"
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    blas = "?"
    try:
        from threadpoolctl import threadpool_info

        info = [i for i in threadpool_info() if i.get("user_api") == "blas"]
        if info:
            blas = f"{info[0].get('internal_api')} {info[0].get('version')}"
    except ImportError:
        pass
    return (f"nproc={os.cpu_count()}, CPU={cpu}, numpy {np.__version__}, "
            f"scipy {scipy.__version__}, BLAS {blas}")


def report(name: str, base_t: float | None, fast_t: float | None, agree: str) -> None:
    """Print one result line: baseline time, articss time, ratio, agreement."""
    if base_t is None or fast_t is None:
        print(f"{name}: agreement {agree}")
        return
    print(f"{name}: baseline {base_t:.3f} s, articss {fast_t:.3f} s, "
          f"ratio {base_t / fast_t:.1f}x, agreement {agree}")
