"""The CPU time of a manoeuvre's dynamic part, for bump_speed.py and turn_speed.py (a helper,
not a benchmark: run alone it only prints this help)."""

from __future__ import annotations

import time


def cpu_of_phases() -> dict:
    """Count the CPU time of the dynamic part (``manoeuvres.runner._run_phases``, the phases after
    the settle) into the returned dict: on a shared machine wall time measures the load, the
    process's CPU time what the run costs (simulated / CPU: the real-time factor on a core of
    its own)."""
    # imported here: the child's PYTHONPATH picks the tree
    from chassisfe.manoeuvres import runner as manoeuvre

    out = {"cpu_dynamic_s": 0.0}
    inner = manoeuvre._run_phases

    def timed(*args, **kwargs):
        t0 = time.process_time()
        try:
            return inner(*args, **kwargs)
        finally:
            out["cpu_dynamic_s"] += time.process_time() - t0
    manoeuvre._run_phases = timed
    return out


if __name__ == "__main__":
    import argparse

    argparse.ArgumentParser(prog="benchmarks/phase_timing.py", description=__doc__).parse_args()
    print(__doc__)
