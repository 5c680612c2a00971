"""The tubes' gauges as sizing parameters, and their utilisations with derivatives
(docs/optimisation.md; the responses' assembly is ``analyses/design/sizing.py``).

Design x = (OD_1, t_1, ...) per design group, entering the FE model through c = (A_1, I_1,
...): the 3-node beams are linear in each element's area and second moment
(``fe/parametric.py``). The utilisations are those of ``analyses/strength/study.py``: von Mises at
``points`` angles at both ends of every tube element over its allowable (welded at the
frame's joints), and the axial compression over the member's Euler/Johnson load (Shigley
4.12-4.13). Their derivative has two parts: through the displacements (``u_gradient``, for
the adjoint) and explicit in the section (A, I, r_o, the wall and the element stiffness in
f = K_e T u_e), by complex step (``explicit_gradient``), exact to round-off.
"""

from __future__ import annotations

import numpy as np

from ...errors import InputError
from ...fe.parametric import beam_local_parts
from ...model.design import Design


def tube_area(od, t):
    return np.pi * t * (od - t)


def tube_inertia(od, t):
    return np.pi / 64 * (od ** 4 - (od - 2 * t) ** 4)


def section_jacobian(od, t):
    """(n, 2, 2): d(A, I)/d(OD, t) per group."""
    ri2 = od - 2 * t
    return np.stack([np.stack([np.pi * t, np.pi * (od - 2 * t)], -1),
                     np.stack([np.pi / 16 * (od ** 3 - ri2 ** 3), np.pi / 8 * ri2 ** 3], -1)],
                    -2)


def x_of(sizes) -> np.ndarray:
    """The design vector (OD, wall per group) of catalogue sizes."""
    return np.array([v for s in sizes for v in (s.od, s.wall)])


def c_of_tubes(x: np.ndarray) -> np.ndarray:
    od, t = x[0::2], x[1::2]
    c = np.empty(len(x), dtype=np.result_type(x, float))
    c[0::2], c[1::2] = tube_area(od, t), tube_inertia(od, t)
    return c


def ks(values: np.ndarray, rho: float):
    """Kreisselmeier-Steinhauser aggregate of ``values`` and its weights (summing to 1)."""
    vmax = values.max()
    w = np.exp(rho * (values - vmax))
    s = w.sum()
    return vmax + np.log(s) / rho, w / s


class TubeStresses:
    """Element data of the chassis's tube elements for the utilisations (module docstring):
    ``element_group`` the design group of each element (-1: fixed section)."""

    def __init__(self, block, frame, model, design: Design, element_group, design_elems,
                 points: int):
        self.element_group = element_group
        self.n_groups = len(design.groups)
        ne = len(block.nodes)
        self.ne = ne
        KA, KI = beam_local_parts(block)
        Kfull, _ = block.local_matrices()
        Kfix = Kfull.copy()
        Kfix[design_elems] = 0.0
        self.KA, self.KI, self.Kfix = KA, KI, Kfix
        self.rotation = block.rotation
        named = np.zeros(model.n_nodes, bool)
        named[[model.node(n) for n in frame.names]] = True
        ends = block.nodes[:, [0, -1]]
        tube = np.zeros(ne, bool)
        od_e, t_e = np.zeros(ne), np.zeros(ne)
        allow = np.ones((ne, 2))
        E_e, Sy_e, Lm_e = np.ones(ne), np.ones(ne), np.ones(ne)
        for m, member in enumerate(block.members):
            sec = frame.sections[member.section]
            el = np.flatnonzero(block.member_of == m)
            if sec.shape != "tube":
                continue
            mat = frame.materials[member.material or frame.default_material]
            if mat.yield_strength is None:
                raise InputError(f"material {mat.name!r} has no yield strength",
                                 field="materials")
            tube[el] = True
            od_e[el], t_e[el] = sec.dims
            allow[el] = np.where(named[ends[el]], mat.welded_yield or mat.yield_strength,
                                 mat.yield_strength)
            E_e[el], Sy_e[el] = mat.E, mat.yield_strength
            Lm_e[el] = design.effective_length * np.linalg.norm(
                frame.position(member.b) - frame.position(member.a))
        self.tube = np.flatnonzero(tube)
        self.od_fixed, self.t_fixed = od_e, t_e
        self.allow, self.E_e, self.Sy_e, self.KL_e = allow, E_e, Sy_e, Lm_e
        theta = 2 * np.pi * np.arange(points) / points
        self.cos, self.sin = np.cos(theta), np.sin(theta)
        self.element_labels = [f"{block.members[block.member_of[e]].a}-"
                               f"{block.members[block.member_of[e]].b}" for e in range(ne)]

    def _element_sections(self, x):
        od = self.od_fixed.astype(x.dtype)
        t = self.t_fixed.astype(x.dtype)
        eg = self.element_group
        d = eg >= 0
        od[d], t[d] = x[2 * eg[d]], x[2 * eg[d] + 1]
        return od, t

    def utilisations(self, x, ul):
        """Yield (ne_t, 2, np, nc) and buckling (ne_t, 2, nc) utilisations of the tube
        elements for the tube design ``x`` (may be complex: complex step) and the local
        element displacements ``ul`` (ne, 18, nc), and what their u-gradient needs."""
        c = c_of_tubes(x)
        eg = self.element_group
        tubes = self.tube
        A_el = np.where(eg >= 0, c[2 * np.maximum(eg, 0)], 0.0)
        I_el = np.where(eg >= 0, c[2 * np.maximum(eg, 0) + 1], 0.0)
        Kl = (self.Kfix[tubes] + A_el[tubes, None, None] * self.KA[tubes]
              + I_el[tubes, None, None] * self.KI[tubes])
        fl = np.einsum("eij,ejc->eic", Kl, ul[tubes]).reshape(len(tubes), 3, 6, -1)
        f = np.stack([-fl[:, 0], fl[:, 2]], axis=1)             # (ne_t, 2, 6, nc)
        od, t = self._element_sections(x)
        od, t = od[tubes], t[tubes]
        A, I = tube_area(od, t), tube_inertia(od, t)
        ro, rm = od / 2, od / 2 - t / 2
        J = 2 * I
        y = ro[:, None] * self.cos[None]                        # (ne_t, np)
        z = ro[:, None] * self.sin[None]
        shear = 1 / (np.pi * rm * t)
        N, V2, V3, Tq, M2, M3 = (f[:, :, k] for k in range(6))  # (ne_t, 2, nc)
        X = lambda a: a[:, None, None, None]                    # noqa: E731
        sigma = (N[:, :, None] / X(A) + M2[:, :, None] * z[:, None, :, None] / X(I)
                 - M3[:, :, None] * y[:, None, :, None] / X(I))
        tau = (Tq[:, :, None] * X(ro / J)
               + (V3[:, :, None] * self.cos[None, None, :, None]
                  - V2[:, :, None] * self.sin[None, None, :, None]) * X(shear))
        vm = np.sqrt(sigma ** 2 + 3 * tau ** 2 + 1e-12)
        allow = self.allow[tubes][:, :, None, None]
        gy = vm / allow
        E, Sy, KL = self.E_e[tubes], self.Sy_e[tubes], self.KL_e[tubes]
        euler = np.pi ** 2 * E * I / KL ** 2
        johnson = A * Sy - Sy ** 2 * KL ** 2 * A ** 2 / (4 * np.pi ** 2 * E * I)
        slender = KL * np.sqrt(np.real(A) / np.real(I))
        pcr = np.where(slender >= np.pi * np.sqrt(2 * E / Sy), euler, johnson)
        gb = -N / pcr[:, None, None]
        parts = dict(sigma=sigma, tau=tau, vm=vm, allow=allow, A=A, I=I, J=J, ro=ro,
                     shear=shear, y=y, z=z, pcr=pcr, Kl=Kl)
        return gy, gb, parts

    def u_gradient(self, w, gy_shape, P, nc):
        """d KS / d ul as local element loads (ne, 18, nc) for the KS weights ``w``."""
        ne, nt = self.ne, len(self.tube)
        ny = int(np.prod(gy_shape))
        wy = w[:ny].reshape(gy_shape) / P["allow"]
        wb = w[ny:].reshape(gy_shape[:2] + gy_shape[3:])
        ds = wy * P["sigma"] / P["vm"]
        dt = wy * 3 * P["tau"] / P["vm"]
        X = lambda a: a[:, None, None]                          # noqa: E731
        df = np.zeros((nt, 2, 6, nc))
        df[:, :, 0] = ds.sum(2) / X(P["A"]) - wb / X(P["pcr"])
        df[:, :, 4] = np.einsum("esnc,en->esc", ds, P["z"]) / X(P["I"])
        df[:, :, 5] = -np.einsum("esnc,en->esc", ds, P["y"]) / X(P["I"])
        df[:, :, 3] = dt.sum(2) * X(P["ro"] / P["J"])
        df[:, :, 1] = -np.einsum("esnc,n->esc", dt, self.sin) * X(P["shear"])
        df[:, :, 2] = np.einsum("esnc,n->esc", dt, self.cos) * X(P["shear"])
        dfl = np.zeros((nt, 3, 6, nc))
        dfl[:, 0], dfl[:, 2] = -df[:, 0], df[:, 1]
        dul = np.zeros((ne, 18, nc))
        dul[self.tube] = np.einsum("eji,ejc->eic", P["Kl"], dfl.reshape(nt, 18, -1))
        return dul

    def explicit_gradient(self, x, ul, w, gy_shape):
        """d KS / d x at fixed displacements, by complex step (h = 1e-30)."""
        h = 1e-30
        ny = int(np.prod(gy_shape))
        wb = w[ny:].reshape(gy_shape[:2] + gy_shape[3:])
        eg = self.element_group
        d_x = np.zeros(len(x))
        for k in range(2):
            xc = x.astype(complex)
            xc[k::2] += 1j * h
            gyc, gbc, _ = self.utilisations(xc, ul)
            wyk = (w[:ny].reshape(gy_shape) * gyc.imag / h).sum(axis=(1, 2, 3))
            wbk = (wb * gbc.imag / h).sum(axis=(1, 2))
            per_el = np.zeros(self.ne)
            per_el[self.tube] = wyk + wbk
            d_x[k::2] = np.bincount(eg[eg >= 0], weights=per_el[eg >= 0],
                                    minlength=self.n_groups)
        return d_x

    def critical(self, k, shape_y, shape_b, cases):
        ny = int(np.prod(shape_y))
        if k < ny:
            e, s, _, case = np.unravel_index(k, shape_y)
            weld = bool(self.allow[self.tube[e], s] < self.Sy_e[self.tube[e]])
            mode = "yield at weld" if weld else "yield"
        else:
            e, s, case = np.unravel_index(k - ny, shape_b)
            mode = "buckling"
        return {"member": self.element_labels[self.tube[e]], "case": cases[case].name,
                "mode": mode}
