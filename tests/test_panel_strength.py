"""Panel strength: shell strain recovery (closed forms, CalculiX COMPOSITE layer stresses),
ply failure criteria (Kaw's worked examples) and the sandwich checks (docs/strength.md)."""

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.linalg import spsolve
from scipy.spatial.transform import Rotation
from typer.testing import CliRunner

from chassisfe.analyses.strength import study as strength
from chassisfe.analyses.statics import twist
from chassisfe.cli import app

from chassisfe.fe.failure import (check_laminate, dimpling_stress, hashin, max_stress,
                                  sandwich_of, tsai_wu, tsai_wu_coefficients, wrinkling_stress)
from chassisfe.fe.laminate import build_laminate, ply_response, ply_states
from chassisfe.fe.plate_buckling import buckling_factor
from chassisfe.fe.shell import ShellBlock, mesh_patch, quad_normals
from chassisfe.fe.mesh import MeshOptions
from chassisfe.fe.shell_strains import shell_strains
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.model.layup import parse_layup
from chassisfe.model.loadcases import LoadCase
from chassisfe.model.materials import AS4_3501_6, HEXCEL_A1_64, OrthotropicMaterial

import ccx_shell

MPA = 1e6
ROTATION = Rotation.from_euler("xyz", [30, 50, -70], degrees=True).as_matrix()


def patch_test(lam, N, M, distort, R, phi_deg=25.0):
    """A 300 x 200 mm plate whose boundary nodes follow the exact CLT field of the resultants
    (N, M) (material axis at phi in the plate's plane, plate turned by R): the interior is
    solved, every element's recovered strains and resultants returned with the exact ones."""
    e = np.linalg.solve(lam.ABD, np.r_[N, M])
    e0, k = e[:3], e[3:]
    mesh = mesh_patch(np.array([[0, 0, 0], [0.3, 0, 0], [0.3, 0.2, 0], [0, 0.2, 0]]), 6, 4)
    xy = mesh.coords.copy()
    inner = np.setdiff1d(np.arange(len(xy)), mesh.boundary)
    xy[inner, :2] += np.random.default_rng(1).uniform(-distort, distort, (len(inner), 2))
    c, s = np.cos(np.radians(phi_deg)), np.sin(np.radians(phi_deg))
    block = ShellBlock("p", xy @ R.T, mesh.quads, lam, material_axes=R @ [c, s, 0.0])
    X, Y = xy[:, 0] * c + xy[:, 1] * s, -xy[:, 0] * s + xy[:, 1] * c
    um, vm = e0[0] * X + e0[2] / 2 * Y, e0[1] * Y + e0[2] / 2 * X
    w = -(k[0] * X ** 2 + k[2] * X * Y + k[1] * Y ** 2) / 2          # gamma = 0
    ry, rx = k[0] * X + k[2] * Y / 2, -(k[1] * Y + k[2] * X / 2)       # kappa = (ry,x, -rx,y, ..)
    trans = np.column_stack([um * c - vm * s, um * s + vm * c, w]) @ R.T
    rot = np.column_stack([rx * c - ry * s, rx * s + ry * c, 0 * w]) @ R.T
    exact = np.concatenate([trans, rot], axis=1).ravel()
    n = exact.size
    r, cc, v = block.stiffness_coo()
    K = coo_matrix((v, (r, cc)), shape=(n, n)).tocsc()
    fixed = np.zeros(n, bool)
    for d in range(6):
        fixed[6 * mesh.boundary + d] = True
    free = np.flatnonzero(~fixed)
    u = exact.copy()
    u[free] = spsolve(K[free][:, free], -K[free][:, fixed] @ exact[fixed])
    return shell_strains(block, u), e0, k


@pytest.mark.parametrize("R", [np.eye(3), ROTATION])
def test_in_plane_tension_gives_A_inverse_N_on_a_distorted_mesh(R):
    """Off-axis laminate (A16 != 0), material axis 25 deg off the elements' own x axes
    (which differ element to element on the distorted mesh), the plate turned in space."""
    lam = build_laminate(parse_layup("[30/-45/0/60]_S"))
    N = np.array([1000.0, -300.0, 200.0])
    st, e0, _ = patch_test(lam, N, np.zeros(3), 0.01, R)
    np.testing.assert_allclose(e0, np.linalg.solve(lam.A, N), rtol=1e-12)
    assert np.abs(st.eps0 - e0).max() < 1e-6 * np.abs(e0).max()
    assert np.abs(st.kappa).max() < 1e-6 * np.abs(e0).max() / lam.thickness
    assert np.abs(st.N - N).max() < 1e-6 * np.abs(N).max()


@pytest.mark.parametrize("R", [np.eye(3), ROTATION])
def test_pure_bending_gives_D_inverse_M(R):
    """Pure moments on a rectangular mesh (Quad4's bending is exact there; on distorted quads
    its bilinear w cannot follow the quadratic deflection), D16 != 0, plate turned in space."""
    lam = build_laminate(parse_layup("[30/-45/0/60]_S"))
    M = np.array([2.0, -1.0, 0.5])
    st, _, k = patch_test(lam, np.zeros(3), M, 0.0, R)
    np.testing.assert_allclose(k, np.linalg.solve(lam.D, M), rtol=1e-12)
    assert np.abs(st.kappa - k).max() < 1e-6 * np.abs(k).max()
    assert np.abs(st.eps0).max() < 1e-6 * np.abs(k).max() * lam.thickness
    assert np.abs(st.M - M).max() < 1e-6 * np.abs(M).max()
    assert np.abs(st.Q).max() < 1e-6 * np.abs(M).max() / 0.05


def test_ply_states_are_the_clt_ply_response():
    lam = build_laminate(parse_layup("[0/45/90/-30/0/60]_T"))
    N, M = [1e4, -2e3, 5e3], [3.0, 1.0, -2.0]
    ref = ply_response(lam, N, M)
    e = np.linalg.solve(lam.ABD, np.r_[N, M])
    strain, stress = ply_states(lam, e[:3], e[3:])
    np.testing.assert_allclose(stress, ref.stress[:, [0, 2]], rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(strain, ref.strain[:, [0, 2]], rtol=1e-12, atol=1e-18)


# --- failure criteria: Kaw, Mechanics of Composite Materials, 2nd ed. (CRC, 2006) ---------

#: Kaw Table 2.1, graphite/epoxy (T300/5208): strengths only matter here
KAW_GRAPHITE = OrthotropicMaterial("kaw-graphite-epoxy", 181e9, 10.3e9, 10.3e9, 0.28, 0.28,
                                   0.4, 7.17e9, 7.17e9, 3.0e9, None, xt=1500 * MPA,
                                   xc=1500 * MPA, yt=40 * MPA, yc=246 * MPA, s12=68 * MPA)


def kaw_ply_state():
    """Kaw Examples 2.15-2.19: a 60 deg ply under sigma_x = 2, sigma_y = -3, tau_xy = 4 MPa;
    the book's local stresses sigma1 = 1.714, sigma2 = -2.714, tau12 = -4.165 MPa."""
    c, s = np.cos(np.radians(60)), np.sin(np.radians(60))
    sx, sy, t = 2 * MPA, -3 * MPA, 4 * MPA
    local = np.array([c * c * sx + s * s * sy + 2 * c * s * t,
                      s * s * sx + c * c * sy - 2 * c * s * t,
                      -c * s * sx + c * s * sy + (c * c - s * s) * t])
    np.testing.assert_allclose(local / MPA, [1.714, -2.714, -4.165], atol=5e-4)
    return local


def test_kaw_example_max_stress():
    """Kaw Example 2.15: the strength ratio is 16.33 (shear governs)."""
    R, mode = max_stress(kaw_ply_state(), KAW_GRAPHITE)
    assert round(float(R), 2) == 16.33 and mode == 4


def test_kaw_example_tsai_wu():
    """Kaw Example 2.19: H2 = 2.093e-8 /Pa, H11 = 4.444e-19, H22 = 1.016e-16,
    H66 = 2.163e-16, H12 = -3.360e-18 /Pa^2 (H12 = -1/2 sqrt(H11 H22)), SR = 22.39."""
    F1, F2, F11, F22, F66, F12 = tsai_wu_coefficients(KAW_GRAPHITE)
    assert F1 == 0.0
    np.testing.assert_allclose([F2, F11, F22, F66, F12],
                               [2.093e-8, 4.444e-19, 1.016e-16, 2.163e-16, -3.360e-18],
                               rtol=5e-4)
    R, _ = tsai_wu(kaw_ply_state(), KAW_GRAPHITE)
    assert round(float(R), 2) == 22.39


def test_hashin_modes_against_hand_solutions():
    """Hashin 1980 plane stress, each mode solved by hand for the Kaw ply (S_T = S12)."""
    m = KAW_GRAPHITE
    s1, s2, t = kaw_ply_state()
    R, mode = hashin(np.array([s1, s2, t]), m)
    fibre = 1 / np.sqrt((s1 / m.xt) ** 2 + (t / m.s12) ** 2)           # fibre tension
    a = (s2 / (2 * m.s12)) ** 2 + (t / m.s12) ** 2                       # matrix compression
    b = ((m.yc / (2 * m.s12)) ** 2 - 1) * s2 / m.yc
    matrix = (-b + np.sqrt(b * b + 4 * a)) / (2 * a)
    assert R == pytest.approx(min(fibre, matrix), rel=1e-12)
    assert mode == (0 if fibre < matrix else 3)
    # uniaxial states reach exactly the strengths, in every mode
    for state, allowable, expected in (([1, 0, 0], m.xt, 0), ([-1, 0, 0], m.xc, 1),
                                      ([0, 1, 0], m.yt, 2), ([0, -1, 0], m.yc, 3)):
        R, mode = hashin(np.array(state, float) * MPA, m)
        assert R * MPA == pytest.approx(allowable, rel=1e-12) and mode == expected
    for crit in (tsai_wu, max_stress):
        for state, allowable in (([1, 0, 0], m.xt), ([0, -1, 0], m.yc), ([0, 0, 1], m.s12)):
            assert crit(np.array(state, float) * MPA, m)[0] * MPA == pytest.approx(
                allowable, rel=1e-12)


def test_reserve_factor_scales_the_state_onto_the_envelope():
    """R times the state lies on the Tsai-Wu surface (the quadratic a R^2 + b R = 1)."""
    F1, F2, F11, F22, F66, F12 = tsai_wu_coefficients(KAW_GRAPHITE)
    rng = np.random.default_rng(3)
    states = rng.normal(size=(50, 3)) * [400 * MPA, 60 * MPA, 40 * MPA]
    R, _ = tsai_wu(states, KAW_GRAPHITE)
    s1, s2, t = (states * R[:, None]).T
    value = F1 * s1 + F2 * s2 + F11 * s1 ** 2 + F22 * s2 ** 2 + F66 * t ** 2 + 2 * F12 * s1 * s2
    np.testing.assert_allclose(value, 1.0, rtol=1e-10)


# --- sandwich checks ------------------------------------------------------------------------

def test_sandwich_checks_by_hand():
    lam = build_laminate(parse_layup("[45/-45/0/90/c12.7]_S"))
    sw = sandwich_of(lam)
    tf = 4 * 0.127e-3
    assert sw.face_thickness == pytest.approx((tf, tf)) and sw.d == pytest.approx(12.7e-3 + tf)
    Nx, Qxz, Qyz = -50e3, 1e3, 500.0
    e = np.linalg.solve(lam.A, [Nx, 0.0, 0.0])
    c = check_laminate(lam, e[None, :, None], np.zeros((1, 3, 1)),
                       np.array([[[Qxz], [Qyz]]]))
    tau = np.array([Qxz, Qyz]) / sw.d
    np.testing.assert_allclose(c.tau_core[0, 0], tau)
    core = HEXCEL_A1_64
    assert c.core_shear_rf[0, 0] == pytest.approx(
        1 / np.hypot(tau[0] / core.core_shear_l, tau[1] / core.core_shear_w))
    # the faces carry nearly all of Nx; E_f, nu_f of the face's own A-inverse (the sandwich
    # holds the face flat: its B and D play no part), quasi-isotropic so E_x = E_y
    a = np.linalg.inv(build_laminate(parse_layup("[45/-45/0/90]_T")).A)
    E_f, nu_f = 1 / (tf * a[0, 0]), -a[0, 1] / a[0, 0]
    assert sw.face_modulus[0] == pytest.approx(E_f, rel=1e-9)
    sigma = c.face_stress[0, 0, 0]
    assert sigma == pytest.approx(Nx / (2 * tf), rel=0.005)
    wr = 0.5 * (E_f * core.E3 * min(core.G13, core.G23)) ** (1 / 3)
    assert wrinkling_stress(E_f, core.E3, core.G23) == pytest.approx(wr)
    assert c.wrinkling_rf[0, 0] == pytest.approx(wr / -sigma, rel=1e-9)
    dm = 2 * E_f / (1 - nu_f ** 2) * (tf / core.cell_size) ** 2
    assert dimpling_stress(E_f, nu_f, tf, core.cell_size) == pytest.approx(dm)
    assert c.dimpling_rf[0, 0] == pytest.approx(dm / -sigma, rel=1e-9)


# --- CalculiX COMPOSITE shell layer stresses ------------------------------------------------

@pytest.mark.slow
@pytest.mark.ccx
@pytest.mark.skipif(shutil.which("ccx") is None, reason="CalculiX ccx not on PATH")
def test_ply_stresses_against_calculix_composite_layers(tmp_path):
    """The 170 x 60 mm cantilevered [0/45/90/-30/0/60]_T plate of tests/test_shell.py, a
    tip shear (1 N) and a tip tension (1000 N). CalculiX (S8R, *SHELL SECTION, COMPOSITE,
    17 x 6) prints the stresses at the 2 x 2 x 2 integration points of each layer in the
    layer's orientation axes; their mean over the four in-plane points is the value at the
    element centre (the fields are linear in x there), at z = z_mid -+ t_ply / (2 sqrt 3).
    Ours: a 51 x 18 Quad4 mesh whose element centred on the same point (85, 25 mm)."""
    layup = parse_layup("[0/45/90/-30/0/60]_T")
    lam = build_laminate(layup)
    length, width, nx, ny = 0.17, 0.06, 17, 6
    nodes, _ = ccx_shell.s8r_plate(length, width, nx, ny)
    tip = np.isclose(nodes[:, 0], length)
    cases = [(3, ccx_shell.edge_load(nodes, tip, 1, "y", 1.0)),
             (1, ccx_shell.edge_load(nodes, tip, 1, "y", 1000.0))]
    probe = 2 * nx + 8                                        # centre (85, 25) mm
    ccx_shell.write_deck(tmp_path / "plate.inp", layup, length, width, nx, ny, 0, cases, [probe])
    ccx = [step[probe] for step in ccx_shell.step_stresses(ccx_shell.run(tmp_path))]

    mesh = mesh_patch([[0, 0, 0], [length, 0, 0], [length, width, 0], [0, width, 0]], 51, 18)
    block = ShellBlock("plate", mesh.coords, mesh.quads, lam)
    n = 6 * len(mesh.coords)
    r, c, v = block.stiffness_coo()
    K = coo_matrix((v, (r, c)), shape=(n, n)).tocsc()
    fixed = np.zeros(n, bool)
    for d in range(6):
        fixed[6 * mesh.sides[3] + d] = True
    free = np.flatnonzero(~fixed)
    edge = mesh.sides[1]
    share = np.r_[0.5, np.ones(len(edge) - 2), 0.5] / (len(edge) - 1)
    element = 7 * 51 + 25
    np.testing.assert_allclose(mesh.coords[mesh.quads[element]].mean(axis=0)[:2], [0.085, 0.025])
    g = 1 / np.sqrt(3)
    worst = 0.0
    for (dof, total), S in zip(((2, 1.0), (0, 1000.0)), ccx):
        f = np.zeros(n)
        f[6 * edge + dof] = total * share
        u = np.zeros(n)
        u[free] = spsolve(K[free][:, free], f[free])
        st = shell_strains(block, u)
        _, stress = ply_states(lam, st.eps0[element], st.kappa[element])   # (plies, 2, 3)
        ours = np.stack([stress[:, 0] * (1 + g) / 2 + stress[:, 1] * (1 - g) / 2,
                         stress[:, 0] * (1 - g) / 2 + stress[:, 1] * (1 + g) / 2], axis=1)
        layers = S[:, [0, 1, 3]].reshape(len(layup), 2, 4, 3).mean(axis=2)   # sxx syy sxy
        scale = np.abs(layers).max(axis=(0, 1))         # per component, over plies and points
        err = np.abs(ours - layers) / scale
        worst = max(worst, err.max())
        assert err.max() < 0.02, err.max()
    assert worst > 0  # the meshes differ: a real comparison


# --- the strength analysis with panels --------------------------------------------------------

BOX = Path(__file__).parent / "data" / "box_vehicle_panels"


@pytest.mark.parametrize("criterion", ["tsai-wu", "hashin", "max-stress"])
def test_strength_run_checks_panel_elements(criterion):
    """The tub variant under the twist case: a panel row is its worst element, whose reserve
    factor is the smallest of the ply, core shear, wrinkling and dimpling ones; the ply's
    reserve factor is the criterion's on the recovered ply stresses of that element."""
    vehicle = load_vehicle(BOX).with_variant("tub")
    result = strength.run(vehicle, [twist.twist_load_case(vehicle)],
                          MeshOptions(order=1, elements_per_member=2), criterion=criterion)
    rows = [r for r in result.rows() if r["kind"] == "panel"]
    assert [r["member"] for r in rows] == ["tub_driver"]
    assert len([r for r in result.rows() if r["kind"] == "tube"]) == len(result.tubes)
    p = result.panels[0]
    row = rows[0]
    rf = p.reserve_factor()[:, 0]
    assert row["reserve_factor"] == pytest.approx(rf.min()) and row["element"] == rf.argmin()
    e = row["element"]
    st = shell_strains(p.block, result.response.u[:, 0])
    _, stress = ply_states(p.block.laminate, st.eps0[e], st.kappa[e])
    ply = AS4_3501_6
    crit = {"tsai-wu": tsai_wu, "hashin": hashin, "max-stress": max_stress}[criterion]
    plies = [k for k, q in enumerate(p.block.laminate.layup.plies)
             if q.material_name == ply.name]
    assert p.check.ply_rf[e, 0] == pytest.approx(crit(stress[plies], ply)[0].min(), rel=1e-9)
    assert not any("panel tub_driver" in s for s in result.not_checked)


def test_cli_strength_with_panels_writes_the_panel_vtk(tmp_path):
    out = tmp_path / "s"
    loads = tmp_path / "loadcases.yaml"
    loads.write_text("units: SI\nload_cases:\n  - name: front twist\n    acceleration: "
                     "[0, 0, 0]\n    gravity: [0, 0, 0]\n    loads:\n"
                     "      FB1: [0, 0, 500]\n      FB2: [0, 0, -500]\n")
    res = CliRunner().invoke(app, ["strength", str(BOX), "--variant", "c2012", "--order", "1",
                                   "--elements", "2", "--criterion", "hashin", "--loads",
                                   str(loads), "--out", str(out)])
    assert res.exit_code == 0, res.output
    s = json.loads((out / "summary.json").read_text())
    assert s["criterion"] == "hashin" and s["minimum_by_kind"]["panel"]["member"]
    vtk = (out / "panels.vtk").read_text()
    assert "SCALARS utilisation" in vtk and "POLYGONS" in vtk
    assert "panel," in (out / "strength.csv").read_text()
    res = CliRunner().invoke(app, ["strength", str(BOX), "--criterion", "puck", "--loads",
                                   str(loads), "--out", str(tmp_path / "x")])
    assert res.exit_code != 0 and "criterion" in res.output


def test_strength_run_panel_buckling_and_flatwise_compression():
    """The c2012 box floor under its weight at 3 g, held up at the four floor corners (the
    loads balance the weight: inertia relief adds next to nothing). Flatwise: the core's allowable
    over the floor's areal mass (plies and core from the material table) times 3 g times the
    normal's vertical part. Buckling: the plate is the outline's mean sides, its reserve
    factor fe/plate_buckling's on the panel's mean resultants; off by default."""
    vehicle = load_vehicle(BOX).with_variant("c2012")
    mesh = MeshOptions(order=1, elements_per_member=2)
    model = strength.build_chassis(vehicle, mesh).model
    g, corners = 9.80665, ("FB1", "FB4", "RB1", "RB4")
    # vertical corner forces whose resultant is the weight through the centre of mass
    r = np.array([vehicle.frame.position(n) for n in corners]) - model.centre_of_mass()
    f = np.linalg.lstsq(np.vstack([np.ones(4), r[:, 0], r[:, 1]]),
                        [-3 * g * model.structural_mass(), 0.0, 0.0], rcond=None)[0]
    lift = {n: (0.0, 0.0, fz, 0.0, 0.0, 0.0) for n, fz in zip(corners, f)}
    case = LoadCase("3 g", lift, gravity=(0.0, 0.0, 3 * g))
    down = LoadCase("-3 g", {n: tuple(-v for v in f) for n, f in lift.items()},
                    gravity=(0.0, 0.0, -3 * g))                  # the floor's N changes sign
    result = strength.run(vehicle, [case, down], mesh, panel_buckling=True)
    # the consistent mass's moment of a uniform field is not quite the lumped centre's
    assert np.abs(result.response.acceleration).max() < 1e-3
    p = next(p for p in result.panels if p.name == "floor_driver")
    lam = p.block.laminate
    t = np.diff(lam.z)
    areal = sum(t[k] * (HEXCEL_A1_64.rho if k == 8 else AS4_3501_6.rho) for k in range(len(t)))
    assert lam.areal_mass == pytest.approx(areal, rel=1e-12)
    nz = np.abs(quad_normals(p.block.coords, p.block.quads)[:, 2])
    np.testing.assert_allclose(p.check.flatwise_rf[:, 0],
                               HEXCEL_A1_64.core_compression / (areal * 3 * g * nz), rtol=1e-4)
    xyz = {n: vehicle.frame.position(n) for n in ("MH4", "MH1", "FH1", "FH4")}
    side = lambda a, b: np.linalg.norm(xyz[a] - xyz[b])               # noqa: E731
    across = (side("MH4", "MH1") + side("FH4", "FH1")) / 2            # along the loft edge
    between = (side("MH4", "FH4") + side("MH1", "FH1")) / 2
    assert sorted((p.plate.a, p.plate.b)) == pytest.approx(sorted((across, between)))
    D = lam.D - lam.B @ np.linalg.solve(lam.A, lam.B)
    np.testing.assert_allclose(p.plate.N[:, 1], -p.plate.N[:, 0], rtol=1e-6)
    expect = [buckling_factor(p.plate.a, p.plate.b, D, p.plate.N[:, j],
                              shear=(lam.shear[1, 1], lam.shear[0, 0])) for j in (0, 1)]
    assert np.isinf(expect[0]) and np.isfinite(expect[1])           # -3 g compresses it
    np.testing.assert_allclose(p.plate.reserve_factor, expect, rtol=1e-12)
    for row in (r for r in result.rows() if r["member"] == "floor_driver"
                and r["case"] == "-3 g"):
        assert row["buckling_rf"] == pytest.approx(expect[1], rel=1e-12)
        assert row["reserve_factor"] <= min(expect[1], row["flatwise_rf"])
    assert not any("buckling" in s for s in result.not_checked)
    off = strength.run(vehicle, [case], mesh)
    assert off.panels[0].plate is None and any("buckling" in s for s in off.not_checked)
