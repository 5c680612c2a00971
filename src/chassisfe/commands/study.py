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


FIGURES = ("none", "png", "all")
"""``--figures``: ``none`` (no PNG: report.html and the CSV, Markdown, JSON, NetCDF and VTK
files need none), ``png`` (the two twist-distribution figures of all variants beside the
tables), ``all`` (those and each variant folder's PNGs: its twist distributions, twist
against load and the first mode of each kind)."""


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
        figures: str = typer.Option(
            "none", "--figures", help="PNG figures: none (report.html needs none), png (the "
            "twist distributions of all variants), all (also each variant folder's)"),
    ):
        """Twist distribution and free-free modes of every variant (of a vehicle folder, or of
        a bare frame: base and rigid); report.html, tables."""
        from ..analyses.modal import on_suspension as suspension_modal
        from ..analyses.statics import twist as twist_analysis
        from ..analyses.modal.free_free import run_free_free
        from ..assembly.chassis import build_chassis
        from ..errors import InputError
        from ..fe.classify import FREE_FREE_KINDS
        from ..fe.mesh import MeshOptions
        from ..report.interactive import build_report
        from ..report.study import write_study, write_timings

        with user_errors():
            t0, c0 = time.perf_counter(), time.process_time()
            phases = ("load", "chassis", "twist", "free_free_modes", "suspension_modes")
            wall = dict.fromkeys(phases, 0.0)
            cpu = dict(wall)
            bounded(modes, "--modes")
            if figures not in FIGURES:
                raise InputError(f"must be one of {', '.join(FIGURES)}, got {figures!r}",
                                 field="--figures")
            vehicle = load_any(example, nodes, lines, units, material, abaqus, stations,
                               hardpoints)
            names = (list(vehicle.variant_names()) if variants == "all"
                     else [v.strip().lower() for v in variants.split(",") if v.strip()])
            models = [select(vehicle, n) for n in names]
            mesh = MeshOptions()
            corner_model: twist_analysis.TwistSupport = (
                "connectors" if vehicle.suspension is not None else "spider")
            twists, spiders, studies, on_suspension = [], [], [], []
            wall["load"], cpu["load"] = time.perf_counter() - t0, time.process_time() - c0
            per_variant: dict[str, dict[str, dict]] = {}
            for v in models:
                vw, vc = per_variant.setdefault(v.variant, {"wall_s": {}, "cpu_s": {}}).values()

                def phase(name, vw=vw, vc=vc):
                    return _both(timed(wall, name, cpu), timed(vw, name, vc))

                # the variant's chassis, built once: the twist models, the free-free modes
                # and the model on the suspension start from it (copies; it is not changed)
                with phase("chassis"):
                    chassis = build_chassis(v, mesh)
                with step(f"{v.variant}: static twist ({corner_model})"), phase("twist"):
                    twists.append(twist_analysis.run(v, twist_analysis.DEFAULT_LOADS,
                                                     corner_model, mesh, chassis))
                    if corner_model != "spider":
                        spiders.append(twist_analysis.run(v, twist_analysis.DEFAULT_LOADS,
                                                          "spider", mesh, chassis))
                with step(f"{v.variant}: free-free modes"), phase("free_free_modes"):
                    studies.append(run_free_free(v, modes, mesh, chassis=chassis))
                if vehicle.suspension is not None:
                    with step(f"{v.variant}: modes on the suspension"), phase("suspension_modes"):
                        # the thesis's Table 5.7 model: no driver, no engine (6.1)
                        on_suspension.append(suspension_modal.run(v, modes, mesh,
                                                                  occupants=False,
                                                                  chassis=chassis))
            with step(f"writing {out}"), staged_output(out) as stage:
                # wall and CPU time by phase (s) in summary.json: the writing up to that file,
                # the total from the start of the command (imports not included)
                write_study(stage, vehicle, twists, studies, spiders, on_suspension, wall, t0,
                            cpu, c0, figures=figures, variant_times=per_variant)
                t_report, c_report = time.perf_counter(), time.process_time()
                build_report(stage, vehicle)
                # the page's own time, and the total with it, added to summary.json after
                times = write_timings(stage, time.perf_counter() - t_report,
                                      time.process_time() - c_report, t0, c0)
            spider = {r.variant: r for r in spiders}
            for s, t in zip(studies, twists):
                first = ", ".join(f"{k.replace('_', ' ')} {s.first[k][1]:.1f} Hz"
                                  for k in FREE_FREE_KINDS if k in s.first)
                riley = (f", {spider[s.variant].stiffness_nm_per_deg:.0f} "
                         f"{support('spider', short=True)}" if s.variant in spider else "")
                say(f"  {s.variant:13s} {s.mass_kg:6.2f} kg  twist "
                    f"{t.stiffness_nm_per_deg:.0f} N m/deg {support(corner_model, short=True)}"
                    f"{riley}; {first}")
            say(f"  time: {time_line(times)}")
            say(f"  report: {out / 'report.html'}")


@contextmanager
def _both(a, b):
    """Two context managers as one (a phase's time for the study and for its variant)."""
    with a, b:
        yield


def time_line(times: dict) -> str:
    """summary.json's times as one line: wall (CPU) s of each phase, then the total."""
    wall, cpu = times["wall_s"], times["cpu_s"]
    parts = [f"{k.replace('_', ' ')} {wall[k]:.1f} ({cpu[k]:.1f})" for k in wall
             if k != "total"]
    return (", ".join(parts) + f"; total {wall['total']:.1f} s wall ({cpu['total']:.1f} s CPU"
            ", imports not included)")
