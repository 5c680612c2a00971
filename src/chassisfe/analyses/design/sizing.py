"""Responses and analytic sensitivities of the chassis's tube gauges and panel layups
(docs/optimisation.md).

The design x is the outer diameter and wall of each design group's tubes (``sizing_tubes``),
then per panel group one face's thickness of each ply family and the core
(``sizing_panels``). They enter the FE model through parameters c in which the stiffness and
the mass are linear: (A, I) per tube group, 15 CLT coefficients per panel, so
K(c) = K_0 + sum_j c_j K_j and M(c) = M_0 + sum_j c_j M_j on one pattern, and every response's
gradient is dc/dx^T times its c-gradient. A discrete layup enters through its exact CLT
coefficients (``panel_c``), the continuous design through the smeared faces.

Responses of one evaluation (all load cases, the free-free modes, every sensitivity):

- mass m = m_0 + sum_g rho_g L_g A_g;
- the load cases (``loadcases.yaml`` and the Table 4.1 twist case) by inertia relief: the
  balanced load F_b = F - M R a, a = (R^T M R)^-1 R^T F (F includes the d'Alembert body load
  M b, which depends on the design through M), solved on K with six statically determinate
  supports (chosen by pivoted QR of the rigid-body fields): for a balanced load their
  reactions vanish, and the displacement differs from inertia relief's by a rigid-body
  motion only, to which stresses and relative twist are blind;
- the twist stiffness of Table 4.1 (``analyses/statics/twist.py``: rigid spiders, the rear wheel
  centres fixed, +-F_z at the front ones): the station angles theta_i = (u_z,left -
  u_z,right) / l_i (Eq. 4.1 linearised), interpolated at the axles, k = T / (theta_f -
  theta_r); the per-bay stiffness T / |theta_i - theta_i+1| of the bays between the axles;
  its own factorisation, its matrices the same parts on that model's DOFs;
- the first free-free torsion mode (``fe/classify.py``), frequency f = sqrt(lambda) / 2 pi;
- the tube utilisations (``sizing_tubes``, as ``analyses/strength/study.py``); their exact maximum
  (1 / minimum reserve factor) and the Kreisselmeier-Steinhauser aggregate over every
  element, point and case, KS = g_max + ln(sum exp(rho (g - g_max))) / rho >= g_max (a smooth,
  conservative maximum). The panels' reserve factors are not in it (docs/optimisation.md).

Sensitivities: static responses by the adjoint, one factorisation for all of them
(K lambda = dg/du, dg/dc = partial g / partial c + lambda^T (dF_b/dc - K_j u)); the explicit
dependence of the tube stresses on the section by complex step; the eigenvalue derivative
d lambda / dc_j = phi^T (K_j - lambda M_j) phi for the mass-normalised torsion mode.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ...assembly.chassis import build_chassis
from ...assembly.loads import body_field, nodal_loads
from ...errors import InputError, SolverError
from ...fe.beam import BeamBlock
from ...fe.blas import single_blas_thread
from ...fe.classify import FREE_FREE_KINDS, classify, mode_shares
from ...fe.mesh import MeshOptions
from ...fe.parametric import LinearFamily, beam_linear_parts, coo_matrix, zeroed
from ...fe.shell import ShellBlock
from ...fe.solvers import (expected_rigid_modes, factor_symmetric, start_vector,
                           symmetric_order)
from ...model.design import Design
from ...model.layup import Layup
from ...model.loadcases import LoadCase
from ...model.vehicle import Vehicle
from . import sizing_panels as panels
from .sizing_tubes import (TubeStresses, c_of_tubes, ks, section_jacobian, tube_area,
                           tube_inertia, x_of)
from .sizing_twist import TwistModel
from ..statics.twist import twist_load_case

__all__ = ["Evaluation", "SizingModel", "ks", "tube_area", "tube_inertia", "x_of"]


@dataclass
class Evaluation:
    """One design's responses; ``d*`` their gradients with respect to x (OD, wall per
    tube group, then t_0, t_45, t_90, t_core per panel group; m) where ``gradients`` was
    asked."""

    x: np.ndarray
    mass: float
    twist: float                      # N m / deg
    bays: np.ndarray                  # N m / deg, the bays between the axles
    frequency: float                  # Hz, first torsion mode
    ks: float                         # KS aggregate of the utilisations
    max_utilisation: float            # exact: 1 / minimum reserve factor
    frequencies: np.ndarray           # the elastic modes (Hz)
    kinds: list[str]
    torsion_mode: int                 # 1-based among the elastic modes
    station_angles: np.ndarray        # rad per N m of twist torque, stations in file order
    case_utilisation: np.ndarray      # per case the largest utilisation
    critical: dict = field(default_factory=dict)
    dmass: np.ndarray | None = None
    dtwist: np.ndarray | None = None
    dbays: np.ndarray | None = None
    dfrequency: np.ndarray | None = None
    dks: np.ndarray | None = None

    @property
    def min_rf(self) -> float:
        return 1.0 / self.max_utilisation if self.max_utilisation > 0 else float("inf")


class SizingModel:
    """The chassis of ``vehicle`` with the gauges of ``design`` as variables, under ``cases``
    (the Table 4.1 twist case at ``design.twist_force_n`` is added); module docstring."""

    def __init__(self, vehicle: Vehicle, design: Design, cases: list[LoadCase],
                 n_modes: int = 10, points: int = 36):
        self.vehicle, self.design, self.n_modes, self.points = vehicle, design, n_modes, points
        frame = vehicle.frame
        mesh = MeshOptions(order=2, elements_per_member=design.elements_per_member)
        chassis = build_chassis(vehicle, mesh)
        model = chassis.model
        self.chassis = chassis
        self.n_nodes = model.n_nodes
        self.chassis_nodes = chassis.chassis_nodes
        self.chassis_xyz = model.xyz[chassis.chassis_nodes]
        blocks = [b for b in model.blocks if isinstance(b, BeamBlock) and hasattr(b, "members")]
        if not blocks:
            raise InputError("the chassis has no tubes to size", field="frame")
        block = blocks[0]
        self.block = block
        ng = len(design.groups)
        # design group of each member, and each element
        member_group = np.full(len(block.members), -1)
        for g, grp in enumerate(design.groups):
            for m, member in enumerate(block.members):
                if member.group in grp.lines and (grp.section is None
                                                  or member.section == grp.section):
                    member_group[m] = g
        self.member_group = member_group
        eg = member_group[block.member_of]
        self.element_group = eg
        if np.any(np.bincount(eg[eg >= 0], minlength=ng) == 0):
            empty = [design.groups[g].name for g in range(ng) if not np.any(eg == g)]
            raise InputError(f"design group {empty[0]!r} has no members in variant "
                             f"{vehicle.variant!r}", file=design.file, field=f"groups.{empty[0]}")
        # the initial gauges: the group's largest section (by area)
        x0 = np.zeros(2 * ng)
        self.mixed = []
        for g in range(ng):
            secs = {block.members[m].section for m in np.flatnonzero(member_group == g)}
            if len(secs) > 1:
                self.mixed.append(design.groups[g].name)
            sec = max((frame.sections[s] for s in secs), key=lambda s: s.area)
            x0[2 * g:2 * g + 2] = sec.dims
        self.x0 = x0
        # panels: the shell blocks of each panel group (sizing_panels)
        self._panel_setup(model, design, dict(frame.materials))
        self.x0 = np.concatenate([x0, self.panel_x0])
        self.n_tube_x = 2 * ng
        # matrices: fixed part and per-group parts
        design_elems = np.flatnonzero(eg >= 0)
        base = model.copy()
        design_shells = {id(b) for b in self.panel_blocks}
        base.blocks = [zeroed(b, design_elems) if b is block else b for b in model.blocks
                       if id(b) not in design_shells]
        n_full = model.n_dof
        red = model.reduction()
        T = red.T.tocsr()
        K0, M0 = T.T @ base.stiffness() @ T, T.T @ base.mass() @ T
        kparts, kfull, mparts, mfull = [], [], [], []
        unit_mass = np.zeros(2 * ng + panels.N_COEFFS * len(self.panel_blocks))
        rho_L = block.props["rho"] * block.length
        for g in range(ng):
            parts = beam_linear_parts(block, np.flatnonzero(eg == g))
            for key in ("A", "I"):
                kt, mt = parts[key]
                kfull.append(coo_matrix(kt, n_full))
                mfull.append(coo_matrix(mt, n_full))
            unit_mass[2 * g] = rho_L[eg == g].sum()
        empty = sp.csr_matrix((n_full, n_full))
        for p, shell in enumerate(self.panel_blocks):
            k_parts, m_parts = panels.shell_parts(shell, self.panel_materials[p])
            kfull += [coo_matrix(k, n_full) for k in k_parts] + [empty] * len(m_parts)
            mfull += [empty] * len(k_parts) + [coo_matrix(m, n_full) for m in m_parts]
            unit_mass[2 * ng + panels.N_COEFFS * p + len(k_parts)] = shell.areas.sum()
        kparts = [T.T @ k @ T for k in kfull]
        mparts = [T.T @ m @ T for m in mfull]
        self.unit_mass = unit_mass
        self.fixed_mass = base.structural_mass()
        self.panel_names = [b.name.removeprefix("panels.") for b in self.panel_blocks]
        del self.panel_blocks                   # pyfe3d objects: the model must pickle (Dask)
        c0 = self.c_of(self.x0, self.panel_c0)
        KF, MF = LinearFamily(K0, kparts), LinearFamily(M0, mparts)
        Kr, Mr = KF.matrix(c0), MF.matrix(c0)
        act = np.flatnonzero((abs(Kr).sum(axis=1).A1 + abs(Mr).sum(axis=1).A1) > 0)
        self.act = act
        self.KF, self.MF = KF.restrict(act), MF.restrict(act)
        Ta = T[:, act].tocsc()
        self.Ta = Ta
        R = model.rigid_body_fields(about=model.centre_of_mass())
        self.expected_rigid = expected_rigid_modes(red, R)
        Rq = R[red.masters][act]
        self.Rq = Rq
        _, _, piv = sla.qr(Rq.T, pivoting=True, mode="economic")
        supports = np.sort(piv[:Rq.shape[1]])
        if self.expected_rigid != 6 or np.linalg.matrix_rank(Rq[supports]) < 6:
            raise InputError("the sizing optimisation needs a free chassis (six rigid-body "
                             "modes)", field="frame")
        self.free = np.setdiff1d(np.arange(len(act)), supports)
        # the free DOFs in the factor's pivot order (one ordering: the pattern is fixed)
        self.pivots = self.free[symmetric_order(self.KF.restrict(self.free).matrix(c0))]
        self.KFf = self.KF.restrict(self.pivots)
        # loads: F(c) = F0 + M(c) B (the d'Alembert body load through the mass); the body
        # field is a rigid-body field, which every tie and rigid link keeps (B = T B_q)
        centre = model.centre_of_mass()
        self.cases = list(cases) + [twist_load_case(vehicle, design.twist_force_n)]
        self.twist_case = len(self.cases) - 1
        nc = len(self.cases)
        F0, Bq = np.zeros((len(act), nc)), np.zeros((len(act), nc))
        for k, case in enumerate(self.cases):
            B = body_field(model, case, centre)
            F0[:, k] = (T.T @ nodal_loads(model, case))[act]
            Bq[:, k] = B[red.masters][act]
            if not np.allclose(Ta @ Bq[:, k], B, atol=1e-9 * (1 + np.abs(B).max())):
                raise SolverError(f"sizing: the body field of {case.name!r} breaks a "
                                  "constraint")
        self.F0, self.Bq = F0, Bq
        # the twist stiffness: Table 4.1's model (sizing_twist)
        self.twist_model = TwistModel(vehicle, design, mesh, base, kfull, n_full, c0)
        # elements: DOF gather, tube data (sizing_tubes)
        ne = len(block.nodes)
        dofs = (6 * block.nodes[:, :, None] + np.arange(6)).reshape(ne, -1)
        gather = sp.csr_matrix((np.ones(dofs.size), (np.arange(dofs.size), dofs.ravel())),
                               shape=(dofs.size, n_full))
        self.Q = (gather @ Ta).tocsr()                          # u_e = Q q
        self.QT = self.Q.T.tocsr()
        self.tubes = TubeStresses(block, frame, model, design, eg, design_elems, points)

    def _panel_setup(self, model, design: Design, materials) -> None:
        """The design panels' shell blocks (``panel_blocks``), their group (``panel_group``),
        materials, the hand-made layups' exact coefficients ``panel_c0`` and the groups'
        starting x (the heaviest of each group's hand-made layups)."""
        shells = {b.name: b for b in model.blocks if isinstance(b, ShellBlock)}
        self.panel_blocks, self.panel_group, self.panel_materials = [], [], []
        x0, c0 = [], []
        for g, grp in enumerate(design.panel_groups):
            heaviest = None
            for name in grp.panels:
                block = shells.get(f"panels.{name}")
                if block is None:
                    raise InputError(f"panel {name!r} is not in the chassis of this variant",
                                     file=design.file, field=f"panels.groups.{grp.name}")
                mats = panels.LayupMaterials.of_layup(block.laminate.layup, materials)
                if self.panel_materials and g == self.panel_group[-1] and \
                        (mats.ply, mats.core) != (self.panel_materials[-1].ply,
                                                  self.panel_materials[-1].core):
                    raise InputError(f"panel {name!r}: the panels of a group need one ply "
                                     "and one core material", file=design.file,
                                     field=f"panels.groups.{grp.name}")
                self.panel_blocks.append(block)
                self.panel_group.append(g)
                self.panel_materials.append(mats)
                c0.append(panels.exact_coefficients(block.laminate.layup, mats, materials))
                if heaviest is None or c0[-1][13] > heaviest[0]:
                    heaviest = (c0[-1][13], panels.face_thicknesses(block.laminate.layup))
            x0.append(heaviest[1])
        self.panel_group = np.array(self.panel_group, int)
        self.panel_x0 = np.concatenate(x0) if x0 else np.zeros(0)
        self.panel_c0 = np.concatenate(c0) if c0 else np.zeros(0)
        self.group_materials = [self.panel_materials[int(np.flatnonzero(self.panel_group == g)[0])]
                                for g in range(len(design.panel_groups))]
        self.materials = materials

    def __getstate__(self):
        """Picklable for Dask workers: everything but the vehicle and its FE model."""
        state = dict(self.__dict__)
        state.pop("vehicle", None)
        state.pop("chassis", None)
        return state

    # design maps --------------------------------------------------------------------
    @property
    def n_groups(self) -> int:
        return len(self.design.groups)

    @property
    def bay_names(self) -> list[str]:
        return self.twist_model.bay_names

    @property
    def bay_index(self) -> list[int]:
        return self.twist_model.bay_index

    @property
    def torque(self) -> float:
        return self.twist_model.torque

    @property
    def station_x(self) -> np.ndarray:
        return self.twist_model.station_x

    @property
    def n_panel_groups(self) -> int:
        return len(self.design.panel_groups)

    def c_of(self, x: np.ndarray, panel_c: np.ndarray | None = None) -> np.ndarray:
        """c of x: the tubes' (A, I), then each panel's coefficients, ``panel_c`` (exact,
        of discrete layups) when given, else the smeared faces of x's panel part."""
        nt = self.n_tube_x
        if panel_c is None:
            panel_c = np.concatenate([panels.smeared_coefficients(
                x[nt + 4 * g: nt + 4 * g + 4], self.group_materials[g])[0]
                for g in self.panel_group]) if len(self.panel_group) else np.zeros(0)
        return np.concatenate([c_of_tubes(x[:nt]), panel_c])

    def dc_dx(self, x: np.ndarray) -> sp.csr_matrix:
        nt = self.n_tube_x
        J = section_jacobian(x[0:nt:2], x[1:nt:2])
        tube = sp.block_diag(list(J), format="csr") if nt else sp.csr_matrix((0, 0))
        if not len(self.panel_group):
            return tube
        rows = []
        for g in self.panel_group:
            Jg = panels.smeared_coefficients(x[nt + 4 * g: nt + 4 * g + 4],
                                             self.group_materials[g])[1]
            block = np.zeros((panels.N_COEFFS, 4 * self.n_panel_groups))
            block[:, 4 * g:4 * g + 4] = Jg
            rows.append(block)
        return sp.block_diag([tube, sp.csr_matrix(np.vstack(rows))], format="csr")

    def panel_c_of_layups(self, layups: list[Layup]) -> np.ndarray:
        """The exact coefficients of every design panel for one layup per panel group."""
        return np.concatenate([panels.exact_coefficients(layups[g], self.group_materials[g],
                                                         self.materials)
                               for g in self.panel_group])

    def mass(self, x: np.ndarray, panel_c: np.ndarray | None = None) -> float:
        return float(self.fixed_mass + self.unit_mass @ self.c_of(x, panel_c))

    # evaluation ---------------------------------------------------------------------
    def evaluate(self, x: np.ndarray, gradients: bool = True,
                 panel_c: np.ndarray | None = None) -> Evaluation:
        """The responses of x; ``panel_c`` (``panel_c_of_layups``, ``panel_c0``) puts
        discrete layups on the panels instead of x's smeared faces (then no gradients)."""
        if panel_c is not None and gradients and len(panel_c):
            raise ValueError("gradients are of the continuous design: no panel_c")
        with single_blas_thread():
            return self._evaluate(np.asarray(x, dtype=float), gradients, panel_c)

    def _evaluate(self, x, gradients, panel_c=None):
        c = self.c_of(x, panel_c)
        xt = x[:self.n_tube_x]
        M = self.MF.matrix(c)
        Kf = self.KFf.matrix(c)                     # the free DOFs, in pivot order
        F = self.F0 + M @ self.Bq
        Rq = self.Rq
        MR = M @ Rq
        S = Rq.T @ MR
        a = np.linalg.solve(S, Rq.T @ F)
        Fb = F - MR @ a
        free = self.pivots
        try:
            lu = factor_symmetric(Kf, ordered=True)
        except RuntimeError as exc:
            raise SolverError(f"sizing: the stiffness is singular ({exc})") from None
        q = np.zeros_like(F)
        q[free] = lu.solve(np.ascontiguousarray(Fb[free]))
        ne = self.tubes.ne
        ue = (self.Q @ q).reshape(ne, 6, 3, -1)
        ul = np.einsum("eij,eajc->eaic", self.tubes.rotation, ue).reshape(ne, 18, -1)
        # strength
        gy, gb, P = self.tubes.utilisations(xt, ul)
        rho = self.design.targets.ks_rho
        values = np.concatenate([gy.ravel(), gb.ravel()])
        ks_value, w = ks(values, rho)
        case_util = np.maximum(gy.max(axis=(0, 1, 2)), gb.max(axis=(0, 1)))
        k_flat = int(np.argmax(values))
        critical = self.tubes.critical(k_flat, gy.shape, gb.shape, self.cases)
        # twist (Table 4.1's supported model)
        tw = self.twist_model.solve(c, gradients)
        # modes
        lam, phi, kinds, mode = self._torsion(self.KF.matrix(c), M)
        freqs = np.sqrt(np.abs(lam)) / (2 * np.pi)
        ev = Evaluation(x.copy(), self.mass(x, panel_c), tw.twist, tw.bays,
                        float(freqs[mode]), float(ks_value), float(values.max()), freqs, kinds,
                        mode + 1, tw.theta / self.twist_model.torque, case_util, critical)
        if not gradients:
            return ev
        dcdx = self.dc_dx(x)
        ev.dmass = dcdx.T @ self.unit_mass
        # KS: u-gradient, adjoint, explicit part (tubes) by complex step
        dul = self.tubes.u_gradient(w, gy.shape, P, q.shape[1])
        due = np.einsum("eij,eaic->eajc", self.tubes.rotation, dul.reshape(ne, 6, 3, -1))
        gq = self.QT @ due.reshape(ne * 18, -1)
        lam_ks = np.zeros_like(gq)
        lam_ks[free] = lu.solve(np.ascontiguousarray(gq[free]))
        d_c = self._adjoint(lam_ks, q, a, M, S)
        d_x = np.zeros(len(x))
        d_x[:self.n_tube_x] = self.tubes.explicit_gradient(xt, ul, w, gy.shape)
        ev.dks = d_x + dcdx.T @ d_c
        # twist: one adjoint per station
        dtwist_c, dbays_c = self.twist_model.gradients(tw)
        ev.dtwist = dcdx.T @ dtwist_c
        ev.dbays = (dcdx.T @ dbays_c).T
        # frequency
        ph = phi[:, mode]
        dlam = self.KF.bilinear(ph, ph) - lam[mode] * self.MF.bilinear(ph, ph)
        ev.dfrequency = dcdx.T @ (dlam / (8 * np.pi ** 2 * freqs[mode]))
        return ev

    def _adjoint(self, lam, q, a, M, S):
        """sum over the cases of lambda^T (dF_b/dc_j - K_j q), F_b = F - M R a."""
        Rq = self.Rq
        Ra = Rq @ a
        v = np.linalg.solve(S, Rq.T @ (M @ lam))
        Rv = Rq @ v
        return (self.MF.bilinear(np.hstack([lam - Rv, -lam, Rv]), np.hstack([self.Bq, Ra, Ra]))
                - self.KF.bilinear(lam, q))

    def _torsion(self, K, M):
        n_req = self.n_modes + self.expected_rigid
        sigma = -(2 * np.pi) ** 2
        lu = factor_symmetric(K - sigma * M)
        n = K.shape[0]
        op = spla.LinearOperator((n, n), matvec=lu.solve, dtype=float)
        try:
            lam, vec = spla.eigsh(K, k=n_req, M=M, sigma=sigma, which="LM", OPinv=op,
                                  v0=start_vector(n))
        except spla.ArpackError as exc:
            raise SolverError(f"sizing: eigensolver failed: {exc}") from None
        order = np.argsort(lam)[self.expected_rigid:]
        lam, vec = lam[order], vec[:, order]
        vec = vec / np.sqrt(np.einsum("ij,ij->j", vec, M @ vec))
        u = (self.Ta @ vec).reshape(self.n_nodes, 6, -1)[self.chassis_nodes, :3]
        shares = mode_shares(self.chassis_xyz, u)
        kinds = classify(shares, FREE_FREE_KINDS)
        torsion = [i for i, k in enumerate(kinds) if k == "torsion"]
        if torsion:
            mode = torsion[0]
        else:
            from_share = np.nan_to_num(shares[:, 5])
            mode = int(np.argmax(from_share))
        return lam, vec, kinds, mode
