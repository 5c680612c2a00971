"""The reduced chassis (``ChassisReduction``) cached on disk: a model built once.

Condensing the beam rotations and building the Craig-Bampton / inertia-relief basis is most of a
multibody build (``mbd/vehicle.py``); a second bump or turn on the same car loads it instead.

**Key.** A SHA-256 over everything the reduction is a function of: the assembled FE chassis
itself (node labels and coordinates, the stiffness and lumped mass triplets, the constraint
reduction T, g, masters), which any change of the nodes, members, sections, materials, the
variant's modulus scale or panels, or the mesh options changes; the interface nodes, the
rotational pickups and their marker rings, the coupling patterns (nodes and weights), the
number of fixed-interface modes (or, when the count is left to the rule, the cut-off
frequency); and a code version: :data:`FORMAT` and the source text of the
modules that compute the reduction (``condensed``, ``modes``, ``reduction``, ``flexible``,
``fe/coupling.py``, ``fe/solvers.py``), so an edit of the algorithm is a miss too.

**Safety.** One ``.npz`` file per key (numpy arrays only, read with ``allow_pickle=False``),
written to a temporary file in the same folder and renamed over the target (atomic on POSIX), so
a reader never sees half a file; a file that does not load, or whose stored key, shapes or
format differ, is logged and rebuilt. Only the newest :data:`KEEP` files are kept.

**Where.** ``$CHASSISFE_CACHE_DIR``, else ``$XDG_CACHE_HOME/chassisfe``, else
``~/.cache/chassisfe``; ``CHASSISFE_CACHE=0`` (or ``MBDOptions.cache=False``) switches it off.

**What is stored** (format 2): what cannot be rebuilt cheaply, the mode basis (3n, m) in
float64, and small arrays: node indices, labels and coordinates, the lumped mass (CSR), the
frequencies, the interface nodes, the mesh graph, Psi^T K3 Psi (m, m; exudyn's reduced
stiffness). 4.3 MB on the example (3837 x 129 basis) instead of 122 MB. Not stored: the
dense condensed stiffness K3 (the (3n)^2 doubles of format 1) and the rotations' expansion;
a cached ``CondensedModel`` makes their sparse parts from the chassis when something asks
(``condensed.lazy_condensation``: ``K``, ``expand``, ``stiffness_product``), which the
multibody build does not. Measured on the example and not adopted: a float32 basis (2.3 MB;
frequencies of the reduced model within 4e-8, Psi^T M Psi within 5e-8 of I, but a hit would
no longer give a miss's numbers to the last digit) and ``np.savez_compressed`` (3.4 MB
instead of 4.3, 0.17 s more per write).
"""

from __future__ import annotations

import hashlib
import logging
import os
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from ..fe import coupling as _coupling
from ..fe import solvers as _solvers
from ..fe.model import FEModel
from . import condensed as _condensed
from . import flexible as _flexible
from . import modes as _modes
from . import reduction as _reduction
from .condensed import CondensedModel, lazy_condensation
from .flexible import ChassisReduction
from .modes import ModeBasis
from .reduction import vehicle_reduction

log = logging.getLogger(__name__)

FORMAT = 2                     # bump when the stored layout changes (2: no dense K3)
KEEP = 4                       # newest cache files kept (each ~ 3 n m numbers, module docstring)
ENV_DIR, ENV_SWITCH = "CHASSISFE_CACHE_DIR", "CHASSISFE_CACHE"
CACHED_STAGE = "mode basis from the cache"   # the build stage of a hit (mbd/vehicle.py)
_CODE = (_condensed, _modes, _reduction, _flexible, _coupling, _solvers)


def cache_dir() -> Path:
    """The cache folder (module docstring); not created here."""
    if os.environ.get(ENV_DIR):
        return Path(os.environ[ENV_DIR]).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base).expanduser() / "chassisfe"


def cache_enabled() -> bool:
    return os.environ.get(ENV_SWITCH, "1").strip().lower() not in ("0", "false", "no", "off")


def _code_version() -> bytes:
    h = hashlib.sha256(f"format {FORMAT}".encode())
    for module in _CODE:
        if module.__file__ is None:
            raise RuntimeError(f"{module.__name__} has no source file to hash")
        h.update(Path(module.__file__).read_bytes())
    return h.digest()


def reduction_key(chassis: FEModel, pickups, rotational=(), n_modes: int | None = 20,
                  rings: int = 1, couplings=(), cutoff_hz: float | None = None,
                  marker_forces: bool = False) -> str:
    """Hex SHA-256 of everything :func:`vehicle_reduction` depends on (module docstring)."""
    h = hashlib.sha256(_code_version())

    def add(tag: str, a) -> None:
        a = np.ascontiguousarray(a)
        h.update(f"{tag}:{a.dtype.str}:{a.shape}".encode())
        h.update(a.tobytes())

    def add_text(tag: str, items) -> None:
        h.update(f"{tag}:".encode() + "\x1f".join(map(str, items)).encode() + b"\x1e")

    add_text("labels", chassis.labels)
    add("xyz", chassis.xyz.astype(float))
    for tag, A in (("K", chassis.stiffness()), ("M", chassis.mass(lumped=True))):
        A = A.tocsr()
        A.sum_duplicates()
        A.sort_indices()
        add(tag + ".indptr", A.indptr.astype(np.int64))
        add(tag + ".indices", A.indices.astype(np.int64))
        add(tag + ".data", A.data)
    red = chassis.reduction()
    T = red.T.tocsr()
    T.sum_duplicates()
    T.sort_indices()
    add("T.shape", np.array(T.shape))
    add("T.indptr", T.indptr.astype(np.int64))
    add("T.indices", T.indices.astype(np.int64))
    add("T.data", T.data)
    add("g", red.g)
    add("masters", np.asarray(red.masters, dtype=np.int64))
    add_text("pickups", pickups)
    add_text("rotational", rotational)
    add("n_modes, rings", np.array([-1 if n_modes is None else int(n_modes), int(rings)]))
    add("cutoff_hz", np.array([np.nan if n_modes is not None or cutoff_hz is None
                               else float(cutoff_hz)]))
    for nodes, weights in couplings:
        add_text("coupling nodes", nodes)
        add("coupling weights", np.asarray(weights, dtype=float))
    if marker_forces:                      # absent before the flag: old keys stay valid
        add_text("marker forces", [1])
    return h.hexdigest()


def cached_vehicle_reduction(chassis: FEModel, pickups, rotational=(), n_modes: int | None = 20,
                             rings: int = 1, couplings=(), cutoff_hz: float | None = None,
                             use_cache: bool = True, marker_forces: bool = False,
                             progress=None) -> ChassisReduction:
    """:func:`vehicle_reduction` through the disk cache (a miss builds and stores it);
    ``progress(stage)`` is told when ``"condensation"`` and ``"mode basis"`` start (a miss) or
    ``"mode basis from the cache"`` (a hit)."""
    args = (chassis, tuple(pickups), tuple(rotational), n_modes, rings, tuple(couplings),
            cutoff_hz, bool(marker_forces))
    if not (use_cache and cache_enabled()):
        return vehicle_reduction(*args, progress=progress)
    key = reduction_key(*args)
    path = cache_dir() / f"reduction-{key[:32]}.npz"
    if path.exists():
        if progress is not None:
            progress(CACHED_STAGE)
        try:
            red = load_reduction(path, key, chassis)
            os.utime(path)                         # newest-used for the pruning
            log.info("chassis reduction from the cache %s", path)
            return red
        except Exception as exc:                   # any unreadable file is rebuilt
            log.warning("chassis reduction cache %s unreadable (%s: %s): rebuilding", path,
                        type(exc).__name__, exc)
    red = vehicle_reduction(*args, progress=progress)
    # Psi^T K3 Psi once, for the file and for exudyn
    red = replace(red, stored_stiffness=red.reduced_stiffness())
    try:
        save_reduction(path, key, red)
        _prune(path.parent)
    except OSError as exc:                         # a read-only home is no error
        log.warning("chassis reduction not cached (%s)", exc)
    return red


def save_reduction(path: Path, key: str, red: ChassisReduction) -> None:
    """Write ``red`` to ``path`` atomically (temporary file in the same folder, renamed)."""
    cm, basis, A = red.condensed, red.basis, red.adjacency.tocsr()
    M = cm.M.tocsr()
    arrays = {
        "key": np.array(key), "format": np.array(FORMAT),
        "nodes": cm.nodes, "labels": np.array(cm.labels, dtype=str), "xyz": cm.xyz,
        "reduced_K": red.reduced_stiffness(),
        "M_data": M.data, "M_indices": M.indices, "M_indptr": M.indptr,
        "M_shape": np.array(M.shape),
        "basis": basis.matrix, "frequencies_hz": basis.frequencies_hz,
        "kind": np.array(basis.kind), "interface_nodes": basis.interface_nodes,
        "adj_indices": A.indices, "adj_indptr": A.indptr, "adj_shape": np.array(A.shape),
        "interfaces": np.array(["\x1f".join(s) for s in red.interfaces], dtype=str),
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.stem + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            np.savez(handle, **arrays)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def load_reduction(path: Path, key: str, chassis: FEModel) -> ChassisReduction:
    """The reduction stored in ``path``; ValueError if it is not the one for ``key``."""
    with np.load(path, allow_pickle=False) as z:
        if int(z["format"]) != FORMAT or str(z["key"]) != key:
            raise ValueError("stored key or format differs")
        labels = tuple(str(s) for s in z["labels"])
        nodes, xyz, Kr = z["nodes"], z["xyz"], z["reduced_K"]
        n = len(nodes)
        M = sp.csr_matrix((z["M_data"], z["M_indices"], z["M_indptr"]),
                          shape=tuple(z["M_shape"]))
        basis = ModeBasis(z["basis"], z["frequencies_hz"], str(z["kind"]), z["interface_nodes"])
        A = sp.csr_matrix((np.ones(len(z["adj_indices"]), dtype=bool), z["adj_indices"],
                           z["adj_indptr"]), shape=tuple(z["adj_shape"]))
        interfaces = tuple(tuple(s.split("\x1f")) if s else () for s in map(str, z["interfaces"]))
    m = basis.matrix.shape[1]
    if (len(labels) != n or xyz.shape != (n, 3) or M.shape != (3 * n, 3 * n)
            or basis.matrix.shape[0] != 3 * n or Kr.shape != (m, m)
            or len(basis.frequencies_hz) != m or A.shape != (n, n)
            or not (np.all(np.isfinite(Kr)) and np.all(np.isfinite(basis.matrix)))):
        raise ValueError("stored arrays are inconsistent")
    # the stiffness's sparse parts are made from the chassis if something asks for them
    cm = CondensedModel(nodes, labels, xyz, M, lazy_condensation(chassis))
    return ChassisReduction(cm, basis, A, interfaces, stored_stiffness=Kr)


def _prune(folder: Path, keep: int = KEEP) -> None:
    """Delete all but the ``keep`` most recently used cache files (and stale temporaries)."""
    files = sorted(folder.glob("reduction-*.npz"), key=lambda p: p.stat().st_mtime, reverse=True)
    for p in files[keep:]:
        p.unlink(missing_ok=True)
    now = time.time()
    for p in folder.glob("reduction-*.tmp"):
        if now - p.stat().st_mtime > 3600:
            p.unlink(missing_ok=True)
