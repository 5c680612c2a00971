"""``chassisfe study``: the main job on a vehicle: twist distribution and free-free modes of
every chassis variant, with the comparison tables of the thesis (4.3-4.4, 5.2.1, 5.2.4); the
files of report/study.py."""

from __future__ import annotations

import time
from contextlib import contextmanager
from pathlib import Path
from typing import Optional

import typer

from ..io.outdir import staged_output
from ..report.thesis import support
from ._common import (
    abaqus_option, bounded, hardpoints_option, lines_option, load_any, material_option,
    nodes_option, say, select, stations_option, step, units_option, user_errors)


@contextmanager
def timed(wall: dict, phase: str, cpu: dict | None = None):
    """Add the wall time of the block to ``wall[phase]`` (s), and its CPU time (this process,
    all threads) to ``cpu[phase]``: on a shared machine the wall time includes the waits."""
    t, c = time.perf_counter(), time.process_time()
    try:
        yield
    finally:
        wall[phase] = wall.get(phase, 0.0) + time.perf_counter() - t
        if cpu is not None:
            cpu[phase] = cpu.get(phase, 0.0) + time.process_time() - c


def register(app: typer.Typer) -> None:
    @app.command()
    def study(
        example: Optional[Path] = typer.Argument(None, help="vehicle folder (vehicle.yaml)"),
        out: Path = typer.Option(Path("out/study"), "--out", help="output folder"),
        variants: str = typer.Option("all", help="comma-separated variants, or all"),
        modes: int = typer.Option(20, help="number of elastic modes"),
        nodes: Optional[Path] = nodes_option(),
        lines: Optional[Path] = lines_option(),
        abaqus: Optional[Path] = abaqus_option(),
        units: str = units_option(),
        material: str = material_option(),
        stations: Optional[Path] = stations_option(),
        hardpoints: Optional[Path] = hardpoints_option(),
    ):
        """Twist distribution and free-free modes of every variant (of a vehicle folder, or of
        a bare frame: base and rigid); report.html, tables."""
        from ..analyses.modal import on_suspension as suspension_modal
        from ..analyses.statics import twist as twist_analysis
        from ..analyses.modal.free_free import run_free_free
        from ..fe.classify import FREE_FREE_KINDS
        from ..fe.mesh import MeshOptions
        from ..report.interactive import build_report
        from ..report.study import write_study

        with user_errors():
            t0, c0 = time.perf_counter(), time.process_time()
            wall = dict.fromkeys(("load", "twist", "free_free_modes", "suspension_modes"), 0.0)
            cpu = dict(wall)
            bounded(modes, "--modes")
            vehicle = load_any(example, nodes, lines, units, material, abaqus, stations,
                               hardpoints)
            names = (list(vehicle.variant_names()) if variants == "all"
                     else [v.strip().lower() for v in variants.split(",") if v.strip()])
            models = [select(vehicle, n) for n in names]
            mesh = MeshOptions()
            corner_model = "connectors" if vehicle.suspension is not None else "spider"
            twists, spiders, studies, on_suspension = [], [], [], []
            wall["load"], cpu["load"] = time.perf_counter() - t0, time.process_time() - c0
            for v in models:
                with step(f"{v.variant}: static twist ({corner_model})"), timed(wall, "twist", cpu):
                    twists.append(twist_analysis.run(v, twist_analysis.DEFAULT_LOADS,
                                                     corner_model, mesh))
                    if corner_model != "spider":
                        spiders.append(twist_analysis.run(v, twist_analysis.DEFAULT_LOADS,
                                                          "spider", mesh))
                with step(f"{v.variant}: free-free modes"), timed(wall, "free_free_modes", cpu):
                    studies.append(run_free_free(v, modes, mesh))
                if vehicle.suspension is not None:
                    with (step(f"{v.variant}: modes on the suspension"),
                          timed(wall, "suspension_modes", cpu)):
                        # the thesis's Table 5.7 model: no driver, no engine (6.1)
                        on_suspension.append(suspension_modal.run(v, modes, mesh,
                                                                  occupants=False))
            with step(f"writing {out}"), staged_output(out) as stage:
                # wall time by phase (s) in summary.json: the writing up to that file, the
                # total from the start of the command (imports not included)
                write_study(stage, vehicle, twists, studies, spiders, on_suspension, wall, t0,
                            cpu, c0)
                build_report(stage, vehicle)
            spider = {r.variant: r for r in spiders}
            for s, t in zip(studies, twists):
                first = ", ".join(f"{k.replace('_', ' ')} {s.first[k][1]:.1f} Hz"
                                  for k in FREE_FREE_KINDS if k in s.first)
                riley = (f", {spider[s.variant].stiffness_nm_per_deg:.0f} "
                         f"{support('spider', short=True)}" if s.variant in spider else "")
                say(f"  {s.variant:13s} {s.mass_kg:6.2f} kg  twist "
                    f"{t.stiffness_nm_per_deg:.0f} N m/deg {support(corner_model, short=True)}"
                    f"{riley}; {first}")
            say(f"  report: {out / 'report.html'}")
