"""Linear multi-point constraints eliminated by a sparse transformation u = T q + g.

Each equation sum_i c_i u_{d_i} = r names one slave DOF (by default its first term, as
Abaqus *EQUATION does). With slave DOFs s and master DOFs m (all the others):
u_s = C_s^{-1} (r - C_m u_m), so T = [I; -C_s^{-1} C_m] (rows permuted back) and
g_s = C_s^{-1} r (Cook et al., *Concepts and Applications of FEA*, 4th ed., Sec. 9.3).
Supports are one-term equations. Rigid links use the small-rotation rigid-body map
u_s = u_m + theta_m x (x_s - x_m), theta_s = theta_m.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import InputError
from .blas import single_blas_thread
from .dofs import DOF_NAMES, DOFS_PER_NODE


@dataclass
class Reduction:
    """u = T q + g; ``masters`` are the global DOFs kept as q (T[masters] = I)."""

    T: sp.csr_matrix
    g: np.ndarray
    masters: np.ndarray
    slaves: np.ndarray

    def expand(self, q: np.ndarray) -> np.ndarray:
        q = np.asarray(q)
        g = self.g if q.ndim == 1 else self.g[:, None]
        return self.T @ q + g

    def reduce_matrix(self, A: sp.spmatrix) -> sp.csc_matrix:
        return (self.T.T @ A @ self.T).tocsc()

    def reduce_load(self, F: np.ndarray, K: sp.spmatrix) -> np.ndarray:
        F = np.asarray(F, dtype=float)
        if not np.any(self.g):
            return self.T.T @ F
        Kg = K @ self.g
        return self.T.T @ (F - (Kg if F.ndim == 1 else Kg[:, None]))


def relative_coefficients(node_a: int, node_b: int, direction, rotation: bool = False,
                          arm=None):
    """DOFs and coefficients of n . (u_b - u_a - theta_a x r) (or n . (theta_b - theta_a)).

    theta_a x r . n = theta_a . (r x n), so the coefficients on theta_a are -(r x n)."""
    n = np.asarray(direction, dtype=float)
    n = n / np.linalg.norm(n)
    a0, b0 = DOFS_PER_NODE * node_a, DOFS_PER_NODE * node_b
    if rotation:
        return (np.concatenate([b0 + 3 + np.arange(3), a0 + 3 + np.arange(3)]),
                np.concatenate([n, -n]))
    r = np.zeros(3) if arm is None else np.asarray(arm, dtype=float)
    return (np.concatenate([b0 + np.arange(3), a0 + np.arange(3), a0 + 3 + np.arange(3)]),
            np.concatenate([n, -n, -np.cross(r, n)]))


class Constraints:
    """Collects linear constraint equations on global DOFs and builds the reduction."""

    def __init__(self, labels=None):
        self._rows: list[tuple] = []
        self._rigid_rows: set[int] = set()
        self._alias: dict[int, tuple[int, np.ndarray]] = {}  # rigid-body node -> (master, d)
        self.labels = labels  # callable node index -> name, for messages

    def copy(self, labels=None) -> "Constraints":
        """The same constraints, independent of this set from here on."""
        new = Constraints(labels if labels is not None else self.labels)
        new._rows = list(self._rows)
        new._rigid_rows = set(self._rigid_rows)
        new._alias = dict(self._alias)
        return new

    def _name(self, dof: int) -> str:
        node, k = divmod(int(dof), DOFS_PER_NODE)
        label = self.labels(node) if self.labels else f"node {node}"
        return f"{label}.{DOF_NAMES[k]}"

    def equation(self, dofs, coefs, rhs: float = 0.0, slave: int | None = None, why: str = "",
                 candidates=None):
        """Add sum_i coefs_i u_{dofs_i} = rhs. The eliminated (slave) DOF is ``slave``; if None,
        or if another equation already took it, it is the first free one of ``candidates``
        (an ordered preference, default the equation's DOFs by decreasing |coef|)."""
        dofs = np.asarray(dofs, dtype=np.int64)
        coefs = np.asarray(coefs, dtype=float)
        keep = coefs != 0.0
        dofs, coefs = dofs[keep], coefs[keep]
        if slave is not None and int(slave) not in dofs:
            raise ValueError("the slave DOF must appear in its equation")
        if candidates is None:
            candidates = dofs[np.argsort(-np.abs(coefs), kind="stable")]
        present = set(dofs.tolist())
        cand = [int(d) for d in candidates if int(d) in present]
        self._rows.append((dofs, coefs, float(rhs), None if slave is None else int(slave), why,
                           list(dict.fromkeys(cand))))

    def fix(self, node: int, dofs=range(6), values=None, why: str = "support"):
        """Prescribe DOFs of a node (values default 0)."""
        values = [0.0] * len(list(dofs)) if values is None else list(values)
        for k, v in zip(list(dofs), values):
            self.equation([DOFS_PER_NODE * node + k], [1.0], v, why=why)

    def equal(self, master: int, slave: int, dofs=range(3), why: str = "tie"):
        """u_slave[k] = u_master[k] for the given DOFs (a JOIN for DOFs 0-2)."""
        for k in dofs:
            s, m = DOFS_PER_NODE * slave + k, DOFS_PER_NODE * master + k
            self.equation([s, m], [1.0, -1.0], slave=s, why=why)

    def rigid_link(self, master: int, slave: int, xyz: np.ndarray, rotations: bool = True,
                   why: str = "rigid link"):
        """Slave follows the master as a rigid body (small rotations)."""
        r = xyz[slave] - xyz[master]
        m, s = DOFS_PER_NODE * master, DOFS_PER_NODE * slave
        rx, ry, rz = r
        # u_s - u_m - theta_m x r = 0
        self.equation([s, m, m + 4, m + 5], [1, -1, -rz, ry], slave=s, why=why)
        self.equation([s + 1, m + 1, m + 5, m + 3], [1, -1, -rx, rz], slave=s + 1, why=why)
        self.equation([s + 2, m + 2, m + 3, m + 4], [1, -1, -ry, rx], slave=s + 2, why=why)
        if rotations:
            for k in (3, 4, 5):
                self.equation([s + k, m + k], [1, -1], slave=s + k, why=why)

    def rigid_body(self, master: int, slaves, xyz: np.ndarray, why: str = "rigid body"):
        """Nodes that move with ``master`` as one rigid body (all 6 DOFs). Other constraints
        that name a DOF of these nodes are rewritten on the master's DOFs, so connectors
        may attach anywhere on the body without chaining constraints."""
        for s in slaves:
            start = len(self._rows)
            self.rigid_link(master, int(s), xyz, rotations=True, why=why)
            self._rigid_rows.update(range(start, len(self._rows)))
            self._alias[int(s)] = (int(master), xyz[int(s)] - xyz[int(master)])

    def _expand(self, dofs: np.ndarray, coefs: np.ndarray):
        """Rewrite terms on rigid-body nodes in the master's DOFs:
        n . u_s = n . u_m + theta_m . (d x n), n . theta_s = n . theta_m.

        Plain Python on the few terms of an equation (numpy's per-call overhead was most of a
        study's constraint build); the same sums in the same order as ``np.cross`` of the arm
        with c e_k and ``np.add.at`` over the terms, so the coefficients are the same."""
        alias = self._alias
        summed: dict[int, float] = {}
        for d, c in zip(dofs.tolist(), coefs.tolist()):
            node, k = divmod(d, DOFS_PER_NODE)
            if node not in alias:
                summed[d] = summed.get(d, 0.0) + c
                continue
            master, arm = alias[node]
            base = DOFS_PER_NODE * master
            summed[base + k] = summed.get(base + k, 0.0) + c
            if k < 3:
                ax, ay, az = arm.tolist()
                # arm x (c e_k), as np.cross computes it: a_y e_z - a_z e_y, ...
                e = [0.0, 0.0, 0.0]
                e[k] = c
                cross = (ay * e[2] - az * e[1], az * e[0] - ax * e[2], ax * e[1] - ay * e[0])
                for j in range(3):
                    summed[base + 3 + j] = summed.get(base + 3 + j, 0.0) + cross[j]
        uniq = np.array(sorted(summed), dtype=np.int64)
        values = np.array([summed[d] for d in uniq.tolist()])
        keep = np.abs(values) > 1e-14 * max(np.abs(values).max(), 1e-300)
        return uniq[keep], values[keep]

    def _expanded_rows(self):
        """Equations with terms on rigid-body nodes rewritten on their masters."""
        if not self._alias:
            return self._rows
        rows = []
        for i, (dofs, coefs, rhs, slave, why, cand) in enumerate(self._rows):
            if i in self._rigid_rows:
                rows.append((dofs, coefs, rhs, slave, why, cand))
                continue
            new_d, new_c = self._expand(dofs, coefs)
            if len(new_d) == 0:
                raise InputError(f"constraint '{why}' acts only within a rigid body",
                                 field="constraints")
            # preference: the equation's own (non-rigid-body) DOFs in their order, then the
            # rigid-body masters' DOFs the rewriting brought in
            present = set(new_d.tolist())
            own = [d for d in cand if d // DOFS_PER_NODE not in self._alias and d in present]
            rest = [int(d) for d in new_d[np.argsort(-np.abs(new_c), kind="stable")]
                    if int(d) not in own]
            keep_slave = slave if slave is not None and slave in present else None
            rows.append((new_d, new_c, rhs, keep_slave, why, own + rest))
        return rows

    def relative(self, node_a: int, node_b: int, direction, rotation: bool = False,
                 arm=None, why: str = "connector"):
        """Linearised relative motion of b in a's frame along the unit ``direction`` held at
        zero: n . (u_b - u_a - theta_a x r) = 0 with r = x_b - x_a (translations), or
        n . (theta_b - theta_a) = 0 (``rotation``). The slave is preferably a DOF of b."""
        dofs, coefs = relative_coefficients(node_a, node_b, direction, rotation, arm)
        order = np.argsort(-np.abs(coefs), kind="stable")
        on_b = dofs // DOFS_PER_NODE == node_b
        ranked = list(dofs[order][on_b[order]]) + list(dofs[order][~on_b[order]])
        self.equation(dofs, coefs, slave=int(ranked[0]), why=why, candidates=ranked)

    def coupled_nodes(self) -> list[np.ndarray]:
        """The node indices each equation (or rigid-body link) ties together: the graph the
        connectivity check (assembly/chassis.py) adds to the elements'."""
        groups = [np.unique(np.asarray(dofs) // DOFS_PER_NODE) for dofs, *_ in self._rows]
        groups += [np.array([node, master]) for node, (master, _) in self._alias.items()]
        return groups

    def __len__(self):
        return len(self._rows)

    def matrix(self, n_dof: int, rows: slice = slice(None)) -> sp.csr_matrix:
        """The equations as they were written (terms on rigid-body nodes not rewritten on
        their masters), one row each: the C of C u = r whose transpose carries the
        constraint forces (fe/reactions.py)."""
        chosen = self._rows[rows]
        if not chosen:
            return sp.csr_matrix((0, n_dof))
        i = np.concatenate([np.full(len(r[0]), k) for k, r in enumerate(chosen)])
        j = np.concatenate([r[0] for r in chosen])
        v = np.concatenate([r[1] for r in chosen])
        return sp.csr_matrix((v, (i, j)), shape=(len(chosen), n_dof))

    def _assign_slaves(self, equations) -> np.ndarray:
        """One distinct slave DOF per equation: single-choice equations (supports) first,
        then those with a declared slave, then by fewest candidates; a DOF that two
        equations must both take is an error."""
        taken: dict[int, int] = {}
        slaves = np.full(len(equations), -1, dtype=np.int64)
        order = sorted(range(len(equations)),
                       key=lambda i: (len(equations[i][5]) > 1, equations[i][3] is None,
                                      len(equations[i][5])))
        for i in order:
            dofs, coefs, _, wanted, why, cand = equations[i]
            if wanted is not None and wanted not in taken:
                choice = wanted
            else:
                weight = {int(d): abs(c) for d, c in zip(dofs, coefs)}
                free = [d for d in cand if d not in taken]
                if not free:
                    dof = wanted if wanted is not None else int(cand[0])
                    other = equations[taken[dof]][4] if dof in taken else "another constraint"
                    raise InputError(f"DOF {self._name(dof)} is constrained twice ({why} and "
                                     f"{other})", field="constraints")
                # the first preferred DOF with a pivot not much smaller than the best free one
                big = 0.1 * max(weight[d] for d in free)
                choice = next(d for d in free if weight[d] >= big)
            taken[choice] = i
            slaves[i] = choice
        return slaves

    def build(self, n_dof: int) -> Reduction:
        if not self._rows:
            eye = sp.identity(n_dof, format="csr")
            return Reduction(eye, np.zeros(n_dof), np.arange(n_dof), np.array([], dtype=int))
        equations = self._expanded_rows()
        slaves = self._assign_slaves(equations)
        m = len(slaves)
        rows = np.concatenate([np.full(len(r[0]), i) for i, r in enumerate(equations)])
        cols = np.concatenate([r[0] for r in equations])
        vals = np.concatenate([r[1] for r in equations])
        rhs = np.array([r[2] for r in equations])
        C = sp.csr_matrix((vals, (rows, cols)), shape=(m, n_dof))
        is_slave = np.zeros(n_dof, dtype=bool)
        is_slave[slaves] = True
        masters = np.flatnonzero(~is_slave)
        Cs = C[:, slaves].tocsc()
        Cm = C[:, masters].tocsc()
        off_diag = Cs - sp.diags(Cs.diagonal())
        if off_diag.nnz == 0 or not np.any(off_diag.data):
            dinv = 1.0 / Cs.diagonal()
            X = sp.diags(dinv) @ Cm
            gs = dinv * rhs
        else:  # chained constraints (a slave appears in another equation)
            try:
                lu = spla.splu(Cs)
            except RuntimeError:
                raise InputError("constraint equations are dependent (a DOF is constrained "
                                 "twice through a chain)", field="constraints") from None
            used = np.flatnonzero(np.diff(Cm.indptr) > 0)  # master columns that appear
            select = sp.csr_matrix((np.ones(len(used)), (np.arange(len(used)), used)),
                                   shape=(len(used), Cm.shape[1]))
            # one BLAS thread: this dense many-column solve took 0.34 s instead of 0.04 s
            # on two OpenBLAS threads when the other core was busy (1316 x 1818, a twist model)
            with single_blas_thread():
                X = sp.csc_matrix(lu.solve(Cm[:, used].toarray())) @ select
            gs = lu.solve(rhs)
        T = sp.vstack([sp.identity(len(masters), format="csr"), -X.tocsr()]).tocsr()
        order = np.concatenate([masters, slaves])
        perm = np.empty(n_dof, dtype=np.int64)
        perm[order] = np.arange(n_dof)
        T = T[perm]
        T.eliminate_zeros()
        g = np.zeros(n_dof)
        g[slaves] = gs
        return Reduction(T.tocsr(), g, masters, slaves)
