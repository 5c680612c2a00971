"""Material cards named in a vehicle folder (``material_cards:`` in vehicle.yaml,
docs/testdata.md): the example's composite floor variant with its ply and core from cards,
and its tubes from a user material, every modulus 1.5 x the library's: linear elasticity
makes every displacement exactly 1 / 1.5 of the example's, so the twist stiffness 1.5 x (the
panels' plies and core must then come from the cards, or the ratio would be the tubes' share
only). Bad cards are one-line errors naming the field."""

from __future__ import annotations

import re
import shutil

import numpy as np
import pytest

from chassisfe.analyses.statics import twist
from chassisfe.errors import InputError
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.model.materials import AS4_3501_6, HEXCEL_A1_64, STEEL
from chassisfe.report.material_card import write_card

from paths import EXAMPLE

S = 1.5
MESH = MeshOptions(order=1, elements_per_member=2)


def _folder(tmp_path, cards_block: str, scale: float = S):
    d = tmp_path / "car"
    shutil.copytree(EXAMPLE, d)
    write_card(AS4_3501_6.scaled(scale), d / "ply.yaml")
    write_card(HEXCEL_A1_64.scaled(scale), d / "core.yaml")
    text = (d / "vehicle.yaml").read_text()
    text = text.replace("ply: AS4-3501-6", "ply: lab-ply").replace("core: HEXCEL-A1-64",
                                                                   "core: lab-core")
    text = re.sub(r"^material: steel.*$", "material: steel-s\nmaterials:\n  steel-s: "
                  f"{{E_gpa: {STEEL.E * scale / 1e9!r}, nu: {STEEL.nu!r}, "
                  f"rho_kg_m3: {STEEL.rho!r}}}\n" + cards_block, text, flags=re.M)
    (d / "vehicle.yaml").write_text(text)
    return d


CARDS = "material_cards: {lab-ply: ply.yaml, lab-core: core.yaml}"


def test_cards_scale_the_twist_stiffness_as_their_moduli(tmp_path):
    base = twist.run(load_vehicle(EXAMPLE).with_variant("c2012"), [600.0], mesh=MESH)
    vehicle = load_vehicle(_folder(tmp_path, CARDS))
    assert vehicle.frame.materials["lab-ply"].E1 == pytest.approx(S * AS4_3501_6.E1, rel=1e-15)
    carded = twist.run(vehicle.with_variant("c2012"), [600.0], mesh=MESH)
    # displacements scale exactly by 1 / S; Eq. 4.1's angle is the arcsin of a displacement
    # ratio, so its sine scales exactly and the stiffness to the arcsin's curvature (~3e-6)
    assert np.sin(np.radians(carded.angle_deg)) == pytest.approx(
        np.sin(np.radians(base.angle_deg)) / S, rel=1e-9, abs=1e-15)
    assert carded.stiffness_nm_per_deg == pytest.approx(S * base.stiffness_nm_per_deg,
                                                        rel=1e-5)
    vehicle.with_variant("rigid")              # the modulus scale also scales a card


@pytest.mark.parametrize("block, message", [
    ("material_cards: {lab-ply: missing.yaml, lab-core: core.yaml}",
     "material_cards.lab-ply"),
    ("material_cards: {steel-s: ply.yaml}", "also a tube material"),
    ("material_cards: [ply.yaml]", "material_cards"),
])
def test_bad_card_entries_are_named(tmp_path, block, message):
    with pytest.raises(InputError, match=re.escape(message)) as exc:
        load_vehicle(_folder(tmp_path, block))
    assert "vehicle.yaml" in str(exc.value)


def test_a_card_with_a_bad_field_names_the_card(tmp_path):
    d = _folder(tmp_path, CARDS)
    (d / "ply.yaml").write_text((d / "ply.yaml").read_text().replace("E2_gpa: ", "E2_gpa: -"))
    with pytest.raises(InputError, match=r"ply\.yaml.*E2_gpa"):
        load_vehicle(d)
