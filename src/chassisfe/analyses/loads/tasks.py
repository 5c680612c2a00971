"""The manoeuvre tasks of ``chassisfe loads --manoeuvres`` (and ``optimise
--refresh-manoeuvres``): each manoeuvre run, and each point of a parameter sweep, is one
independent :class:`Task`, which comes back as a :class:`TaskResult` (the distilled cases and
checks, or the error). The manoeuvres are those of the registry (``manoeuvres/registry.py``: a
name, the options dataclass with its defaults, the run function ``run(vehicle, options) ->
ManoeuvreResult`` and the steady instants); :func:`make_tasks` checks every option a task
gets, and :func:`check_tasks` what needs the vehicle, before anything is built or started.
The tasks are run on Dask by ``analyses/loads/batch.py``.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from ...errors import InputError
from ...fe.mesh import MeshOptions
from ...model.vehicle import Vehicle
from .distill import Distilled
from ...manoeuvres.registry import MANOEUVRES, ManoeuvreSpec, lookup, register


def register_manoeuvre(spec: ManoeuvreSpec) -> None:
    """Make a manoeuvre available to ``chassisfe loads --manoeuvres`` and ``optimise
    --refresh-manoeuvres`` (``manoeuvres/registry.py``)."""
    register(spec)


@dataclass(frozen=True)
class Task:
    """One manoeuvre run: ``label`` (the manoeuvre and its sweep values), the registry name,
    the option overrides (field -> value, SI as the options dataclass takes them)."""

    label: str
    manoeuvre: str
    overrides: tuple[tuple[str, object], ...] = ()


@dataclass
class TaskResult:
    """What a task sends back: the distilled cases (``distilled``) or ``error`` (one line) and
    its ``traceback``; the worker's wall time and CPU time (their ratio: the share of a core
    the task got); ``restarts``: how often a worker died running it (Dask then ran it again
    on another; ``analyses/cluster.worker_restarts``), ``worker`` the one that finished it."""

    task: Task
    distilled: Distilled | None = None
    error: str = ""
    traceback: str = ""
    wall_s: float = 0.0
    cpu_s: float = 0.0
    restarts: int = 0
    worker: str = ""
    cold_imports: tuple[str, ...] = ()   # of :data:`HEAVY_MODULES`, not imported at its start
    cache_hits: int = 0                  # reduced chassis loaded from the disk cache
    started_at: float = 0.0              # its start and end in the worker (time.time())
    ended_at: float = 0.0

    @property
    def ok(self) -> bool:
        return self.distilled is not None

    @property
    def completed(self) -> bool:
        """Distilled from a run that reached its end (not diverged, not interrupted)."""
        return self.distilled is not None and bool(self.distilled.summary.get("completed"))


def parse_value(text: str):
    """A sweep or option value: int, float, true/false, or the text itself."""
    low = text.strip().lower()
    if low in ("true", "false"):
        return low == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text.strip()


def split_key(key: str, option: str = "--set") -> tuple[str | None, str]:
    """(registry name or None, field) of a ``--set``/``--sweep`` key ``name.field`` or
    ``field`` (``turn-braking.decel``; dashes in a field read as underscores)."""
    name, dot, fld = key.strip().rpartition(".")
    fld = fld.strip().replace("-", "_")
    if not fld or (dot and not name.strip()):
        raise InputError(f"{key!r}: use field=... or manoeuvre.field=...", field=option)
    return (lookup(name, f"{option} {key}").name if dot else None), fld


def _targets(key: str, option: str, chosen: list[str]) -> list[tuple[str, str]]:
    """The (manoeuvre, field) pairs a key sets: its own manoeuvre's, or every chosen
    manoeuvre's that has the field."""
    name, fld = split_key(key, option)
    if name is not None:
        if name not in chosen:
            raise InputError(f"{name} is not one of the manoeuvres run ({', '.join(chosen)})",
                             field=f"{option} {key}")
        return [(name, fld)]
    have = [n for n in chosen if fld in MANOEUVRES[n].fields()]
    if not have:
        raise InputError(f"none of {', '.join(chosen)} has a field {fld!r}",
                         field=f"{option} {key}")
    return [(n, fld) for n in have]


def _checked(spec: ManoeuvreSpec, fld: str, value, where: str):
    """``value`` of ``spec``'s field ``fld``, its type and its own range checked, or the
    one-line InputError at ``where`` (the option and key)."""
    try:
        value = spec.value(fld, value)
        spec.make(**{fld: value})
    except InputError as exc:
        other = f"{exc.field}: " if exc.field and exc.field != fld else ""
        raise InputError(f"{spec.name}: {other}{exc.detail}", field=where) from None
    return value


def make_tasks(manoeuvres, sweeps: dict[str, list] | None = None,
               overrides: dict[str, object] | None = None,
               model: dict[str, object] | None = None) -> list[Task]:
    """Every manoeuvre at every point of its sweeps (the product of their values), every
    option checked against the manoeuvre's spec (``manoeuvres/registry.py``) before anything
    runs. A key ``name.field`` (``bump.height``) applies to that manoeuvre only and must be
    one of ``manoeuvres``; a bare ``field`` to every manoeuvre that has it, and to at least
    one. ``sweeps`` (``--sweep``) and ``overrides`` (``--set``) errors name their option and
    key; ``model`` (the command's own options: ``mesh``, ``n_modes``) errors name the field,
    which the command maps to its option."""
    chosen = list(dict.fromkeys(lookup(n).name for n in manoeuvres))
    per: dict[str, dict] = {n: {"set": {}, "sweep": {}} for n in chosen}
    for key, value in (overrides or {}).items():
        for name, fld in _targets(key, "--set", chosen):
            per[name]["set"][fld] = _checked(MANOEUVRES[name], fld, value, f"--set {key}")
    for key, values in (sweeps or {}).items():
        values = list(values)
        if not values:
            raise InputError(f"{key!r}: no values", field=f"--sweep {key}")
        for name, fld in _targets(key, "--sweep", chosen):
            per[name]["sweep"][fld] = [_checked(MANOEUVRES[name], fld, v, f"--sweep {key}")
                                       for v in values]
    tasks = []
    for name in chosen:
        spec = MANOEUVRES[name]
        for fld, value in (model or {}).items():
            spec.value(fld, value)                    # InputError naming the field
        keys = list(per[name]["sweep"])
        for combo in itertools.product(*(per[name]["sweep"][k] for k in keys)):
            point = dict(zip(keys, combo))
            mine = {**(model or {}), **per[name]["set"], **point}
            label = name + "".join(f" {k}={v}" for k, v in point.items())
            try:
                spec.make(**mine)
            except InputError as exc:
                if exc.field in (model or {}):
                    raise
                raise InputError(f"{label}: {exc}", field="--set/--sweep") from None
            tasks.append(Task(label, name, tuple(mine.items())))
    return tasks


def check_tasks(vehicle: Vehicle, tasks) -> None:
    """What the tasks need of the vehicle, checked before anything is built (the steering
    input of a radius, the tyre set, the bumped corners): a one-line InputError naming the
    task otherwise."""
    for task in tasks:
        spec = lookup(task.manoeuvre)
        try:
            spec.prepare(vehicle, spec.make(**dict(task.overrides)))
        except InputError as exc:
            where = f"{task.label}: {exc.field}" if exc.field else task.label
            raise InputError(exc.detail, file=exc.file, line=exc.line, field=where) from None


def model_overrides(mesh: MeshOptions | None, n_modes: int | None) -> dict:
    out: dict[str, object] = {}
    if mesh is not None:
        out["mesh"] = mesh
    if n_modes is not None:
        out["n_modes"] = n_modes
    return out


__all__ = ["MANOEUVRES", "Task", "TaskResult", "check_tasks", "make_tasks", "model_overrides",
           "parse_value", "register_manoeuvre", "split_key"]
