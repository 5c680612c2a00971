"""Material library: the thesis's Appendix A and Table 2.1 (Hyer), converted to SI.

Densities in the thesis are in kg/mm^3 (Table A.3 steel 7.86e-6 kg/mm^3 = 7860 kg/m^3).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TypedDict

from ..errors import InputError

GPA, MPA = 1e9, 1e6
KG_PER_MM3 = 1e9  # kg/mm^3 -> kg/m^3


@dataclass(frozen=True)
class IsotropicMaterial:
    """Linear elastic isotropic material (Pa, kg/m^3), with its allowables where known (Pa):
    yield and ultimate strength of the continuous material and at a weld
    (``allowables_source`` says where they come from)."""

    name: str
    E: float
    nu: float
    rho: float
    source: str = ""
    yield_strength: float | None = None
    ultimate_strength: float | None = None
    welded_yield: float | None = None
    welded_ultimate: float | None = None
    allowables_source: str = ""

    @property
    def G(self) -> float:
        return self.E / (2.0 * (1.0 + self.nu))

    def scaled(self, modulus_scale: float) -> "IsotropicMaterial":
        """Same density, E x scale: the thesis's *Rigid* model (3.2.2)."""
        return replace(self, name=f"{self.name}x{modulus_scale:g}", E=self.E * modulus_scale)

    def check(self, file: str | None = None) -> None:
        for field, value in (("E", self.E), ("rho", self.rho)):
            if not value > 0:
                raise InputError(f"must be positive, got {value}", file=file,
                                 field=f"{self.name}.{field}")
        if not -1.0 < self.nu < 0.5:
            raise InputError(f"Poisson ratio must lie in (-1, 0.5), got {self.nu}", file=file,
                             field=f"{self.name}.nu")


@dataclass(frozen=True)
class OrthotropicMaterial:
    """Orthotropic ply or core in material axes 1 (fibre), 2, 3 (through thickness).

    Allowables (Pa, magnitudes: compressive strengths positive), None where unknown:

    - a ply: ``xt``, ``xc`` along the fibre, ``yt``, ``yc`` across it, ``s12`` in-plane shear,
      ``s_interlaminar`` the interlaminar (1-3) shear strength;
    - a honeycomb core (axis 1 = the ribbon direction L, 2 = W, 3 = the cell axis):
      ``core_shear_l`` (the 1-3 plate shear strength), ``core_shear_w`` (2-3),
      ``core_compression`` (flatwise, stabilised) and ``cell_size`` (m, the inscribed
      diameter of a cell, for intracell dimpling).

    ``allowables_source`` says where they come from.
    """

    name: str
    E1: float
    E2: float
    E3: float
    nu12: float
    nu13: float
    nu23: float
    G12: float
    G13: float
    G23: float
    rho: float | None
    source: str = ""
    xt: float | None = None
    xc: float | None = None
    yt: float | None = None
    yc: float | None = None
    s12: float | None = None
    s_interlaminar: float | None = None
    core_shear_l: float | None = None
    core_shear_w: float | None = None
    core_compression: float | None = None
    cell_size: float | None = None
    allowables_source: str = ""

    @property
    def is_core(self) -> bool:
        """A honeycomb core: it carries the core allowables (L, W shear)."""
        return self.core_shear_l is not None or self.core_shear_w is not None

    @property
    def has_ply_strengths(self) -> bool:
        return None not in (self.xt, self.xc, self.yt, self.yc, self.s12)

    def scaled(self, modulus_scale: float) -> "OrthotropicMaterial":
        """Same density, every modulus x scale (a variant's ``modulus_scale`` on a vehicle's
        own material card, as on its tube materials)."""
        k = float(modulus_scale)
        return replace(self, name=f"{self.name}x{k:g}", E1=self.E1 * k, E2=self.E2 * k,
                       E3=self.E3 * k, G12=self.G12 * k, G13=self.G13 * k, G23=self.G23 * k)

    def check(self, file: str | None = None) -> None:
        for field in ("E1", "E2", "E3", "G12", "G13", "G23"):
            value = getattr(self, field)
            if not value > 0:
                raise InputError(f"must be positive, got {value}", file=file,
                                 field=f"{self.name}.{field}")
        if self.rho is not None and not self.rho > 0:
            raise InputError(f"must be positive, got {self.rho}", file=file,
                             field=f"{self.name}.rho")


class SteelAllowables(TypedDict):
    """An isotropic material's allowables (Pa) and their source, as keyword arguments."""

    yield_strength: float
    ultimate_strength: float
    welded_yield: float
    welded_ultimate: float
    allowables_source: str


#: Formula SAE Rules 2021, F.3.4.2: the properties of any steel for the structural equivalency
#: calculations, non-welded (continuous material) and welded (joints).
FSAE_STEEL_ALLOWABLES = SteelAllowables(yield_strength=305.0 * MPA,
                                        ultimate_strength=365.0 * MPA,
                                        welded_yield=180.0 * MPA, welded_ultimate=300.0 * MPA,
                                        allowables_source="Formula SAE Rules 2021, F.3.4.2")
STEEL = IsotropicMaterial("steel", 204774.283 * MPA, 0.29, 7.86e-6 * KG_PER_MM3,
                          "thesis Table A.3 (4130 steel)", **FSAE_STEEL_ALLOWABLES)
#: AISI 4130 normalized tubing: the handbook's design values for t <= 0.188 in (Ftu 95 ksi,
#: Fty 75 ksi; MIL-HDBK-5J, Sec. 2.3.1), welded as the FSAE rules require (F.3.4.2: any steel).
STEEL_4130 = IsotropicMaterial("4130", 204774.283 * MPA, 0.29, 7.86e-6 * KG_PER_MM3,
                               "thesis Table A.3 (4130 steel)", 517.0 * MPA, 655.0 * MPA,
                               180.0 * MPA, 300.0 * MPA,
                               "MIL-HDBK-5J Sec. 2.3.1 (4130 normalized, t <= 0.188 in); "
                               "welded: Formula SAE Rules 2021, F.3.4.2")
ALUMINIUM = IsotropicMaterial("aluminium", 68947.570 * MPA, 0.33, 2.70e-6 * KG_PER_MM3,
                              "thesis Table A.4")
AS4_3501_6 = OrthotropicMaterial(
    "AS4-3501-6", E1=147.0 * GPA, E2=10.30 * GPA, E3=10.30 * GPA, nu12=0.27, nu13=0.27,
    # Table A.1 gives nu12 only; nu13 = nu12 (transversely isotropic) and nu23 from
    # G23 = E2 / (2 (1 + nu23)) with G23 = 3.70 GPa.
    nu23=10.30 / (2 * 3.70) - 1.0, G12=7.00 * GPA, G13=7.00 * GPA, G23=3.70 * GPA,
    rho=1.6e-6 * KG_PER_MM3, source="thesis Table A.1",
    # Ply strengths: Daniel & Ishai, Engineering Mechanics of Composite Materials, 2nd ed.
    # (Oxford, 2006), Table A.4, AS4/3501-6 carbon/epoxy (the same table's E1 = 147 GPa,
    # E2 = 10.3 GPa, G12 = 7.0 GPa, nu12 = 0.27 are the thesis's Table A.1 values):
    # F1t = 2280, F1c = 1725, F2t = 57, F2c = 228, F6 = 76 MPa; typical (mean) values.
    xt=2280.0 * MPA, xc=1725.0 * MPA, yt=57.0 * MPA, yc=228.0 * MPA, s12=76.0 * MPA,
    # Interlaminar shear strength: no public source for this material system was found and
    # verified here, so it is left unknown (not checked) rather than guessed.
    s_interlaminar=None,
    allowables_source="Daniel & Ishai, Engineering Mechanics of Composite Materials, "
                      "2nd ed., Table A.4 (AS4/3501-6); interlaminar shear: no source")
# Table A.2 labels G23 = 2.0, G13 = 55, G12 = 33 MPa. For a honeycomb core the transverse
# moduli (G13, G23: shear through the thickness, axis 3) carry the sandwich shear and are
# the large ones; the in-plane G12 is tiny (like E1 = E2 = 2 MPa). We read the table as
# in-plane G12 = 2.0 MPa and transverse G13 = 55, G23 = 33 MPa (the ribbon direction
# being the stiffer one); read literally, G23 = 2 MPa would make A44 16x softer.
HEXCEL_A1_64 = OrthotropicMaterial(
    "HEXCEL-A1-64", E1=2.0 * MPA, E2=2.0 * MPA, E3=190.0 * MPA, nu12=0.2, nu13=0.01,
    nu23=0.01, G12=2.0 * MPA, G13=55.0 * MPA, G23=33.0 * MPA, rho=6.4e-8 * KG_PER_MM3,
    source="thesis Table A.2 (Hexcel A1-64-6 honeycomb), shear moduli read as explained",
    # Allowables: Hexcel, "HexWeb Honeycomb Attributes and Properties" (the HexWeb guide),
    # the HRH-10 (Nomex aramid/phenolic) table, grade HRH-10-1/8-4.0: 4.0 lb/ft^3 = 64 kg/m^3,
    # 1/8 in cell, the grade Hexcel's metric name A1-64-3 stands for; its moduli (stabilised
    # compression 28 ksi = 193 MPa, plate shear L 8.6 ksi = 59 MPa, W 4.7 ksi = 32 MPa) are
    # those of Table A.2 (190, 55, 33 MPa). Typical values, as the ply strengths:
    # stabilised compression 575 psi (minimum 470), plate shear L 255 psi (minimum 225),
    # W 140 psi (minimum 115); 1 psi = 6894.757 Pa. Cell size 1/8 in = 3.175 mm.
    core_shear_l=255.0 * 6894.757, core_shear_w=140.0 * 6894.757,
    core_compression=575.0 * 6894.757, cell_size=3.175e-3,
    allowables_source="Hexcel, HexWeb Honeycomb Attributes and Properties, HRH-10 table, "
                      "HRH-10-1/8-4.0 (typical)")
# Table 2.1 (Hyer) gives no densities.
GRAPHITE_POLYMER = OrthotropicMaterial(
    "graphite-polymer", 155.0 * GPA, 12.10 * GPA, 12.10 * GPA, 0.248, 0.248, 0.458,
    4.40 * GPA, 4.40 * GPA, 3.20 * GPA, None, "thesis Table 2.1 (Hyer)")
GLASS_POLYMER = OrthotropicMaterial(
    "glass-polymer", 50.0 * GPA, 15.20 * GPA, 15.20 * GPA, 0.254, 0.254, 0.428,
    4.70 * GPA, 4.70 * GPA, 3.28 * GPA, None, "thesis Table 2.1 (Hyer)")
ALUMINIUM_HYER = IsotropicMaterial("aluminium-hyer", 72.4 * GPA, 0.3, 2700.0,
                                   "thesis Table 2.1 (Hyer); density 2700 kg/m^3 assumed")

MATERIALS: dict[str, IsotropicMaterial | OrthotropicMaterial] = {
    m.name: m for m in (STEEL, STEEL_4130, ALUMINIUM, AS4_3501_6, HEXCEL_A1_64,
                        GRAPHITE_POLYMER, GLASS_POLYMER, ALUMINIUM_HYER)
}


def material(name: str, file: str | None = None, field: str = "material"):
    """Look up a library material by name (case-insensitive)."""
    for key, value in MATERIALS.items():
        if key.lower() == name.strip().lower():
            return value
    raise InputError(f"unknown material {name!r} (library: {', '.join(MATERIALS)})",
                     file=file, field=field)
