"""Composite panels on the chassis (analyses/panels.py) and the panel study (Figs. 2.2-2.3)."""

import csv
import dataclasses
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from chassisfe.analyses.statics import twist
from chassisfe.assembly.chassis import build_chassis
from chassisfe.analyses.modal.free_free import run_free_free
from chassisfe.analyses.modal.panel_study import (PlateOptions, laminate_of, navier_frequency,
                                                  plate_frequencies, run_cores, with_core)
from chassisfe.assembly.panels import mesh_loft
from chassisfe.fe.tie import locate_on_beams
from chassisfe.io.panels_file import parse_panels
from chassisfe.cli import app
from chassisfe.errors import InputError
from chassisfe.fe.beam import BeamBlock
from chassisfe.fe.mesh import MeshOptions
from chassisfe.fe.model import FEModel
from chassisfe.fe.shell import ShellBlock, check_consistent_normals
from chassisfe.fe.solvers import solve_modes, solve_static
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.model.frame import Frame, Member
from chassisfe.model.layup import parse_layup
from chassisfe.model.materials import material
from chassisfe.model.vehicle import Variant, Vehicle
from chassisfe.units import INCH

import ccx_shell
from frames import STEEL, TUBE

PANELS = Path(__file__).parent / "data" / "box_vehicle_panels"
A, B = 0.6, 0.4                  # the flat test frame (m)
THIN = "[45/-45/0/90]_2S"        # 2.03 mm, no core


def box(variant="base"):
    return load_vehicle(PANELS).with_variant(variant)


def flat_vehicle(size_mm, layup=THIN):
    """Four tubes round an A x B rectangle in the x-y plane, one panel inside them."""
    names, xyz = ("C1", "C2", "C3", "C4"), [[0, 0, 0], [A, 0, 0], [A, B, 0], [0, B, 0]]
    members = tuple(Member(a, b, TUBE.key, "ring")
                    for a, b in (("C1", "C2"), ("C2", "C3"), ("C3", "C4"), ("C4", "C1")))
    frame = Frame(names, xyz, members, {TUBE.key: TUBE}, {STEEL.name: STEEL}, STEEL.name)
    panels = {"deck": {"outline": list(names), "layup": layup, "element_size_mm": size_mm}}
    return Vehicle("flat", Path("/no/such/folder"), frame, (), {},
                   {"p": Variant("p", panels=parse_panels(frame, panels))}).with_variant("p")


def beam_nodes(model):
    return np.unique(np.concatenate([b.nodes.ravel() for b in model.blocks
                                     if isinstance(b, BeamBlock)]))


# --- mass, stiffness, rigid modes of the box vehicle --------------------------------------

def test_panel_mass_is_areal_mass_times_area():
    base, floor = (build_chassis(box(v)).model.structural_mass() for v in ("base", "floor"))
    # [45/-45/0/90/45/-45/0/90/c12.7]_S: 16 AS4 plies of 0.127 mm and a 12.7 mm core
    areal = 16 * 0.127e-3 * material("AS4-3501-6").rho + 12.7e-3 * material("HEXCEL-A1-64").rho
    # trapezoid MH4-MH1-FH1-FH4: parallel sides 14 and 12 in, 20 in apart in x, 0.5 in in z
    area = (14 + 12) / 2 * np.hypot(20, 0.5) * INCH ** 2
    assert floor - base == pytest.approx(areal * area, rel=1e-10)


def test_floor_panel_stiffens_the_box_in_torsion_and_keeps_six_rigid_modes():
    result = {}
    for variant in ("base", "floor", "tub"):
        study = run_free_free(box(variant), 8)
        assert study.modes.n_rigid == 6 and study.modes.expected_rigid == 6
        assert study.frequencies_hz[0] > 20.0
        result[variant] = (study.first["torsion"][1],
                           twist.run(box(variant), [100.0, 600.0]).stiffness_nm_per_deg)
    (f0, k0), (f1, k1) = result["base"], result["floor"]
    assert k1 > 2.0 * k0        # measured 89 -> 214 N m/deg
    assert f1 > 1.2 * f0        # measured 53.9 -> 69.9 Hz


def test_panels_share_the_chassis_nodes_and_tie_the_rest_of_their_edges():
    model = build_chassis(box("c2012")).model
    shells = [b for b in model.blocks if isinstance(b, ShellBlock)]
    assert [b.name for b in shells] == ["panels.floor_driver", "panels.floor_feet"]
    for block in shells:  # corners are the frame nodes themselves
        assert {model.labels[n] for n in block.edge_nodes} >= {"FH1", "FH4"}
    # every edge node lies on a floor tube: each is a chassis node or tied in six DOFs
    tied = {int(d) // 6 for d in model.reduction().slaves}
    edge = set(np.concatenate([b.edge_nodes for b in shells]).tolist())
    assert edge <= tied | set(beam_nodes(model).tolist())
    assert len(model.constraints) == 6 * len(edge - set(beam_nodes(model).tolist()))


# --- tie correctness ------------------------------------------------------------------------

@pytest.mark.parametrize("order", [1, 2])
def test_tie_shape_functions_reproduce_the_point_on_the_beam(order):
    model = build_chassis(flat_vehicle(70), MeshOptions(order=order, elements_per_member=3)).model
    shell = next(b for b in model.blocks if isinstance(b, ShellBlock))
    nodes = np.setdiff1d(shell.edge_nodes, beam_nodes(model))  # the tied edge nodes
    found = locate_on_beams(model, nodes)
    assert len(found) == len(nodes) > 0
    for p, block, e, shape in found:
        assert shape.sum() == pytest.approx(1.0)
        np.testing.assert_allclose(shape @ model.xyz[block.nodes[e]], model.xyz[p], atol=1e-12)


def test_ties_remove_the_checkerboard_mode_of_the_free_shell():
    """Free Quad4 meshes have 7 zero-energy modes (fe/shell.py); tied to the tubes, 6."""
    model = build_chassis(flat_vehicle(100), MeshOptions(order=2, elements_per_member=1)).model
    red = model.reduction()
    K = red.reduce_matrix(model.stiffness()).toarray()
    eig = np.linalg.eigvalsh(K / np.abs(K).max())
    assert np.all(np.abs(eig[:6]) < 1e-14) and eig[6] > 1e-8   # measured 1.5e-7
    shell = next(b for b in model.blocks if isinstance(b, ShellBlock))
    alone = FEModel()
    alone.add_nodes(model.xyz, list(map(str, range(model.n_nodes))), named=False)
    r, c, v = shell.stiffness_coo()
    used = np.unique(shell.quads)
    dofs = (6 * used[:, None] + np.arange(6)).ravel()
    Ks = np.zeros((model.n_dof, model.n_dof))
    np.add.at(Ks, (r, c), v)
    Ks = Ks[np.ix_(dofs, dofs)]
    eig = np.linalg.eigvalsh(Ks / np.abs(Ks).max())
    assert np.all(np.abs(eig[:7]) < 1e-14) and eig[7] > 1e-8


def test_panel_clamped_through_the_ties_equals_the_panel_clamped_directly():
    """Every beam node held: the tied edge nodes must be held too, in all six DOFs."""
    model = build_chassis(flat_vehicle(50), MeshOptions(order=2, elements_per_member=3)).model
    for n in beam_nodes(model):
        model.constraints.fix(int(n))
    shell = next(b for b in model.blocks if isinstance(b, ShellBlock))
    K, M = model.stiffness(), model.mass()
    tied = solve_modes(K, M, 6, model.reduction(), model.rigid_body_fields())
    direct = FEModel()
    direct.add_nodes(model.xyz, list(map(str, range(model.n_nodes))), named=False)
    direct.add_block(shell)
    for n in shell.edge_nodes:
        direct.constraints.fix(int(n))
    ref = solve_modes(direct.stiffness(), direct.mass(), 6, direct.reduction(),
                      direct.rigid_body_fields())
    np.testing.assert_allclose(tied.frequencies_hz, ref.frequencies_hz, rtol=1e-9)


def _ccx_deck(path, layup, nx, ny):
    """S8R panel with B32R tubes on its four edges sharing its edge nodes; x = 0 clamped;
    step 1 racking (Fy at both tip corners), step 2 an in-plane couple (+-Fx)."""
    nodes, elements = ccx_shell.s8r_plate(A, B, nx, ny)
    lines = ["*HEADING", "panel tied to a tube frame", "*NODE, NSET=NALL"]
    lines += [f"{k + 1}, {x!r}, {y!r}, {z!r}" for k, (x, y, z) in enumerate(nodes.tolist())]
    lines += ["*ELEMENT, TYPE=S8R, ELSET=PANEL"]
    lines += [f"{e + 1}, " + ", ".join(str(n + 1) for n in c) for e, c in enumerate(elements)]
    lines += ["*ELEMENT, TYPE=B32R, ELSET=TUBES"]
    eid = len(elements)
    for axis, value in ((1, 0.0), (0, A), (1, B), (0, 0.0)):
        ids = np.flatnonzero(np.isclose(nodes[:, axis], value))
        ids = ids[np.argsort(nodes[ids, 1 - axis])]
        for s in range(0, len(ids) - 1, 2):
            eid += 1
            lines.append(f"{eid}, {ids[s] + 1}, {ids[s + 1] + 1}, {ids[s + 2] + 1}")
    lines += ["*MATERIAL, NAME=STEEL", "*ELASTIC", f"{STEEL.E!r}, {STEEL.nu!r}", "*DENSITY",
              f"{STEEL.rho!r}", "*BEAM SECTION, ELSET=TUBES, MATERIAL=STEEL, SECTION=PIPE",
              f"{TUBE.dims[0] / 2!r}, {TUBE.dims[1]!r}", "0., 0., 1."]
    for name in sorted({p.material_name for p in layup.plies}):
        c = ccx_shell.engineering_constants(name)
        lines += [f"*MATERIAL, NAME={ccx_shell._label(name)}",
                  "*ELASTIC, TYPE=ENGINEERING CONSTANTS", ", ".join(f"{v:.12g}" for v in c[:8]),
                  f"{c[8]:.12g}, 294.", "*DENSITY", f"{material(name).rho:.12g}"]
    for angle in sorted({p.angle_deg for p in layup.plies}):
        c, s = np.cos(np.radians(angle)), np.sin(np.radians(angle))
        lines += [f"*ORIENTATION, NAME={ccx_shell._orientation(angle)}, SYSTEM=RECTANGULAR",
                  f"{c:.15g}, {s:.15g}, 0., {-s:.15g}, {c:.15g}, 0."]
    lines += ["*SHELL SECTION, ELSET=PANEL, COMPOSITE"]
    lines += [f"{p.thickness_m:.12g},, {ccx_shell._label(p.material_name)}, "
              f"{ccx_shell._orientation(p.angle_deg)}" for p in layup.plies]
    root = np.flatnonzero(np.isclose(nodes[:, 0], 0.0)) + 1
    tip = [int(np.flatnonzero(np.isclose(nodes[:, 0], A) & np.isclose(nodes[:, 1], y))[0])
           for y in (0.0, B)]
    lines += ["*NSET, NSET=ROOT"] + [", ".join(map(str, root[i:i + 8]))
                                      for i in range(0, len(root), 8)]
    lines += ["*NSET, NSET=TIP", f"{tip[0] + 1}, {tip[1] + 1}", "*BOUNDARY", "ROOT, 1, 6"]
    for dof, signs in ((2, (1, 1)), (1, (1, -1))):
        lines += ["*STEP", "*STATIC", "*CLOAD, OP=NEW"]
        lines += [f"{n + 1}, {dof}, {1000.0 * s}" for n, s in zip(tip, signs)]
        lines += ["*NODE PRINT, NSET=TIP", "U", "*END STEP"]
    path.write_text("\n".join(lines) + "\n")
    return tip


@pytest.mark.slow
@pytest.mark.ccx
def test_in_plane_tie_against_calculix_shared_nodes(tmp_path):
    """The panel as a shear web of a flat tube frame (clamped at x = 0), against CalculiX
    with S8R and B32R sharing nodes. Our meshes do not match (25 mm Quad4, 4 quadratic
    beams per tube), so most edge nodes go through the interpolation tie.

    Only the in-plane response is compared: CalculiX's rigid knots at nodes shared by
    shells and beams stiffen the expanded beams themselves (with a panel 1e4 times softer
    its tip bending was still 23 % below the bare frame's), so its out-of-plane numbers
    are no reference. The panel carries 99 % of the racking load: the bare frame racks
    110 times further."""
    layup = parse_layup(THIN)
    tip = _ccx_deck(tmp_path / "plate.inp", layup, 12, 8)
    steps = ccx_shell.step_displacements(ccx_shell.run(tmp_path))
    theirs = np.array([steps[0][tip[0]][1], steps[1][tip[0]][0]])
    model = build_chassis(flat_vehicle(25), MeshOptions(order=2, elements_per_member=4)).model
    beams = beam_nodes(model)
    for n in beams[np.isclose(model.xyz[beams, 0], 0.0)]:
        model.constraints.fix(int(n))
    F = np.zeros((model.n_dof, 2))
    F[[model.dof("C2", 1), model.dof("C3", 1)], 0] = 1000.0
    F[[model.dof("C2", 0), model.dof("C3", 0)], 1] = [1000.0, -1000.0]
    u = solve_static(model.stiffness(), F, model.reduction())
    ours = np.array([u[model.dof("C2", 1), 0], u[model.dof("C2", 0), 1]])
    np.testing.assert_allclose(ours, theirs, rtol=0.01)


# --- loft -------------------------------------------------------------------------------------

def test_loft_meshes_a_conforming_u_shaped_tub():
    vehicle = box("tub")
    model = build_chassis(vehicle).model
    block = next(b for b in model.blocks if isinstance(b, ShellBlock))
    check_consistent_normals(block.quads)
    p = vehicle.frame.position
    strips = [(p(f"MH{a}"), p(f"MH{b}"), p(f"FH{b}"), p(f"FH{a}")) for a, b in
              ((3, 4), (4, 1), (1, 2))]
    area = sum(0.5 * np.linalg.norm(np.cross(c - a, d - b)) for a, b, c, d in strips)
    assert block.areas.sum() == pytest.approx(area, rel=1e-12)  # planar strips
    # the upper cockpit rails are removed: the tub's top edges are free
    assert not any(m.group == "COCKPIT_UPPER" for m in vehicle.frame.members)
    mesh = mesh_loft(np.array([strips]).reshape(3, 4, 3), 0.04)
    assert len(mesh.boundary) == len(block.edge_nodes)


# --- bad input -------------------------------------------------------------------------------

def _edited(tmp_path, edit, extra_nodes=""):
    folder = tmp_path / "v"
    shutil.copytree(PANELS, folder)
    doc = yaml.safe_load((folder / "vehicle.yaml").read_text())
    edit(doc)
    (folder / "vehicle.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    if extra_nodes:
        with (folder / "nodes.inp").open("a") as handle:
            handle.write(extra_nodes)
    return load_vehicle(folder)


def _floor(key, value):
    return lambda doc: doc["panels"]["floor_driver"].__setitem__(key, value)


def _loft(loft):
    def edit(doc):
        doc["panels"]["floor_driver"].pop("outline")
        doc["panels"]["floor_driver"]["loft"] = loft
    return edit


BAD = {
    "unknown ply": (_floor("ply", "T300"), "panels.floor_driver.ply", "unknown ply material"),
    "unknown core": (_floor("core", "NOMEX"), "panels.floor_driver.core", "unknown core"),
    "zero thickness": (_floor("ply_thickness_mm", 0), "ply_thickness_mm", "positive"),
    "negative thickness": (_floor("ply_thickness_mm", -0.1), "ply_thickness_mm", "positive"),
    "missing node": (_floor("outline", ["MH4", "MH1", "FH1", "XX4"]),
                     "panels.floor_driver.outline", "'XX4' is not in the node file"),
    "crossing edges": (_floor("outline", ["MH4", "FH1", "MH1", "FH4"]), "outline",
                       "edges cross"),
    "non-convex": (_floor("outline", ["MH4", "MH1", "FH1", "NC1"]), "outline", "non-convex at NC1"),
    "repeated node": (_floor("outline", ["MH4", "MH1", "FH1", "MH1"]), "outline",
                      "node MH1 appears twice"),
    "loft lengths": (_loft({"from": ["MH3", "MH4", "MH1"], "to": ["FH3", "FH4"]}),
                     "panels.floor_driver.loft", "same length"),
    "outline and loft": (_floor("loft", {"from": ["MH4", "MH1"], "to": ["FH4", "FH1"]}),
                         "panels.floor_driver", "either outline"),
    "bad layup": (_floor("layup", "[45/-45/0"), "panels.floor_driver.layup", "expected"),
    "unknown key": (_floor("thickness", 3), "panels.floor_driver.thickness", "unknown key"),
    "floating panel": (_floor("outline", ["NC2", "NC3", "NC4", "NC5"]), "panels.floor_driver",
                       "touches no tube"),
    "zero element size": (_floor("element_size_mm", 0), "element_size_mm", "positive"),
    "undefined panel": (lambda doc: doc["variants"]["floor"].__setitem__("panels", ["roof"]),
                        "variants.floor.panels", "'roof' is not defined"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_panel_input_is_one_line_naming_the_field(tmp_path, case):
    edit, field, message = BAD[case]
    with pytest.raises(InputError) as info:   # when the folder is read, or else when meshed
        vehicle = _edited(tmp_path, edit, "** a point inside the floor, then a quad off the "
                          "frame, name=NC\n18., 0., 7.3\n100, 0, 0\n110, 0, 0\n110, 9, 0\n"
                          "100, 9, 0\n")
        build_chassis(vehicle.with_variant("floor"))
    text = str(info.value)
    assert "\n" not in text and "vehicle.yaml:" in text
    assert field in text and message in text


# --- panel study (Figs. 2.2-2.3) and its command ---------------------------------------------

def test_simply_supported_cross_ply_panel_matches_navier():
    options = PlateOptions(element_size=0.025)
    lam = laminate_of("[0/90/0]_S", options)
    f = plate_frequencies(lam, options)
    expected = [navier_frequency(lam, A, B, 1, 1), navier_frequency(lam, A, B, 2, 1)]
    np.testing.assert_allclose(f[:2], expected, rtol=0.01)   # measured 0.3 %, 0.7 %
    clamped = plate_frequencies(lam, dataclasses.replace(options, edges="clamped"))
    assert clamped[0] > 1.8 * f[0]


def test_core_sweep_inserts_the_core_at_the_mid_plane():
    assert with_core("[45/-45/90]_S", 6.35) == "[45/-45/90/c6.35]_S"
    assert with_core("[45/-45/c3]_s", 12.7) == "[45/-45/c12.7]_S"
    assert with_core("[0/90]_S", 0) == "[0/90]_S"
    with pytest.raises(InputError, match="symmetric"):
        with_core("[0/90]_T", 3)
    study = run_cores(["[45/-45/90]_S"], [0, 3, 12.7], PlateOptions(element_size=0.1))
    assert np.all(np.diff(study.frequencies_hz[0, :, 0]) > 0)
    assert np.all(np.diff(study.areal_mass[0]) > 0)


def test_panel_study_command_writes_csv_and_plots(tmp_path):
    out = tmp_path / "ps"
    result = CliRunner().invoke(app, [
        "panel-study", "--length-mm", "600", "--width-mm", "400", "--layups",
        "[45/-45/0]_S,[0/90/0]_S", "--cores-mm", "3,12.7", "--element-size-mm", "100",
        "--modes", "3", "--edges", "clamped", "--out", str(out)])
    assert result.exit_code == 0, result.output
    with open(out / "panel_layups.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 2 * 3 and rows[0]["layup"] == "[45/-45/0]_S"
    with open(out / "panel_cores.csv", newline="") as handle:
        cores = list(csv.DictReader(handle))
    assert len(cores) == 2 * 2 * 3 and cores[-1]["stack"] == "[0/90/0/c12.7]_S"
    assert (out / "panel_layups.png").exists() and (out / "panel_cores.png").exists()
    bad = CliRunner().invoke(app, ["panel-study", "--edges", "pinned", "--out", str(out)])
    assert bad.exit_code == 2 and "edges" in bad.output
