"""``chassisfe study``: the main job on a vehicle: twist distribution and free-free modes of
every chassis variant, with the comparison tables of the thesis (4.3-4.4, 5.2.1, 5.2.4); the
files of report/study.py."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Optional

import typer

from ..io.outdir import staged_output
from ..report.thesis import support
from ._common import (
    abaqus_option, bounded, hardpoints_option, lines_option, load_any, material_option,
    nodes_option, option_errors, say, select, stations_option, step, units_option,
    user_errors)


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
        workers: int = typer.Option(2, help="Dask worker processes of the embedded cluster "
                                    "(forked, one variant each at a time; 1: in this process)"),
    ):
        """Twist distribution and free-free modes of every variant (of a vehicle folder, or of
        a bare frame: base and rigid); report.html, tables."""
        from ..analyses.cluster import check_workers
        from ..analyses.variant_study import PHASES, study_variants
        from ..errors import InputError
        from ..fe.classify import FREE_FREE_KINDS
        from ..report.interactive import build_report
        from ..report.study import write_study, write_timings

        with user_errors():
            t0, c0 = time.perf_counter(), time.process_time()
            bounded(modes, "--modes")
            check_workers(workers)
            if figures not in FIGURES:
                raise InputError(f"must be one of {', '.join(FIGURES)}, got {figures!r}",
                                 field="--figures")
            vehicle = load_any(example, nodes, lines, units, material, abaqus, stations,
                               hardpoints)
            names = (list(vehicle.variant_names()) if variants == "all"
                     else [v.strip().lower() for v in variants.split(",") if v.strip()])
            with option_errors({"--variant": "--variants"}):
                models = [select(vehicle, n) for n in names]
            corner_model = "connectors" if vehicle.suspension is not None else "spider"
            wall = {"load": time.perf_counter() - t0}
            cpu = {"load": time.process_time() - c0}
            n = min(workers, len(models))
            t_variants = time.perf_counter()
            # plain lines, no spinner: a spinner's thread must not be running when the
            # workers fork from this process
            say(f"  {len(models)} variants ({', '.join(names)}): twist ({corner_model}), "
                "free-free modes"
                + (", modes on the suspension" if vehicle.suspension is not None else "")
                + (f", on {n} Dask workers" if n > 1 else ""))
            results = study_variants(models, modes, workers)
            say(f"  variants done ({time.perf_counter() - t_variants:.2f} s)")
            # the variants' section as it took (wall) and its CPU in the workers; by phase,
            # each variant's own times summed (phases_s; side by side they overlap in wall)
            wall["variants"] = time.perf_counter() - t_variants
            cpu["variants"] = sum(sum(r.cpu_s.values()) for r in results)
            phases = {key: {p: sum(getattr(r, key).get(p, 0.0) for r in results)
                            for p in PHASES if any(p in getattr(r, key) for r in results)}
                      for key in ("wall_s", "cpu_s")}
            per_variant = {r.variant: {"wall_s": r.wall_s, "cpu_s": r.cpu_s} for r in results}
            twists = [r.twist for r in results]
            spiders = [r.spider for r in results if r.spider is not None]
            studies = [r.free_free for r in results]
            on_suspension = [r.on_suspension for r in results if r.on_suspension is not None]
            # the CPU totals count the workers' CPU too (a forked worker's is not this one's)
            c0 -= cpu["variants"] if n > 1 else 0.0
            with step(f"writing {out}"), staged_output(out) as stage:
                # wall and CPU time by phase (s) in summary.json: the writing up to that file,
                # the total from the start of the command (imports not included)
                write_study(stage, vehicle, twists, studies, spiders, on_suspension, wall, t0,
                            cpu, c0, figures=figures, variant_times=per_variant,
                            phase_times={**phases, "workers": n})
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


def time_line(times: dict) -> str:
    """summary.json's times as one line: wall (CPU) s of each phase, then the total."""
    wall, cpu = times["wall_s"], times["cpu_s"]
    parts = [f"{k.replace('_', ' ')} {wall[k]:.1f} ({cpu[k]:.1f})" for k in wall
             if k != "total"]
    return (", ".join(parts) + f"; total {wall['total']:.1f} s wall ({cpu['total']:.1f} s CPU"
            ", imports not included)")
