"""A logged run (channels on the logger's clock, SI) and the channel map that says what each
channel is in the model (docs/testdata.md)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..units import STANDARD_GRAVITY

#: quantity -> (SI unit, what the model compares it with)
QUANTITIES = {
    "spring_dl": ("m", "damper potentiometer: spring length change at a corner (extension +)"),
    "rack_travel": ("m", "steering potentiometer: rack travel"),
    "wheel_speed": ("m/s", "wheel speed at a corner (rad/s or rpm times the tyre radius)"),
    "speed": ("m/s", "vehicle speed (GPS): the chassis's forward speed"),
    "acceleration": ("m/s^2", "IMU acceleration along a chassis axis at a point (SAE axes)"),
    "angular_rate": ("rad/s", "IMU angular rate about a chassis axis (SAE: roll x, pitch y)"),
    "strain": ("1", "strain gauge on a tube: strain at a point, angle and direction"),
    "twist_load": ("N", "static twist rig's load cell: Fz on each front wheel centre (LF +z, "
                        "RF -z, Table 4.1)"),
}
#: quantity -> (the unit results are shown in, its factor from SI): strains in microstrain,
#: travel in mm, rates in deg/s, accelerations in g, speeds in km/h (as the loggers show them)
DISPLAY = {"spring_dl": ("mm", 1e3), "rack_travel": ("mm", 1e3), "wheel_speed": ("km/h", 3.6),
           "speed": ("km/h", 3.6), "acceleration": ("g", 1 / STANDARD_GRAVITY),
           "angular_rate": ("deg/s", 57.29577951308232), "strain": ("µε", 1e6),
           "twist_load": ("N", 1.0)}
#: quantities a fit and the alignment use by default (the others are inputs or steady)
DYNAMIC = ("spring_dl", "acceleration", "angular_rate", "strain")
#: the tests a log can record and the correlation recreates (analyses/testdata/recreations.py)
TEST_KINDS = ("bump", "twist", "turn", "skidpad", "launch", "braking", "turn-braking",
              "settle")
#: strain gauge directions: along the tube, at +-45 deg to it, and a +-45 pair read as shear
DIRECTIONS = ("axial", "+45", "-45", "torsion")


@dataclass(frozen=True, eq=False)
class LoggedChannel:
    """One channel: ``values`` in SI (``units`` the file's, ``si_units`` after conversion)."""

    name: str
    units: str
    si_units: str
    values: np.ndarray


@dataclass(frozen=True, eq=False)
class Log:
    """A logger export: ``time`` (s, the logger's clock), channels by name, the file's
    metadata (``format``: motec, aim or plain) and its file name; ``ignored``: the channels
    left out (name -> unit as the file spells it): not in the channel map, or, read without
    one, in a unit pint does not know."""

    time: np.ndarray
    channels: dict[str, LoggedChannel]
    format: str
    metadata: dict = field(default_factory=dict)
    file: str = ""
    ignored: dict[str, str] = field(default_factory=dict)

    @property
    def sample_rate(self) -> float:
        return float(1.0 / np.median(np.diff(self.time)))


@dataclass(frozen=True)
class ChannelSpec:
    """What one logged channel is in the model (the channel map's entry).

    ``quantity`` one of :data:`QUANTITIES`; ``corner`` for spring_dl and wheel_speed;
    ``axis`` (x, y, z; SAE) and ``node`` (a recorded chassis node) or ``position`` (m, chassis
    frame) for the IMU; ``member`` (node a, node b), ``position`` (0..1 from a), ``angle_deg``
    round the tube (from e2 towards e3) or ``facing`` (a global direction the gauge's
    surface faces), ``direction`` (axial, +45, -45 or torsion: the shear strain of a +-45
    pair) and ``gauge_factor`` for a strain gauge (``analyses/testdata/strain_gauges.py``). The
    logged
    values are converted to SI, then ``value = sign * (scale * x + offset)``; ``units``
    overrides the file's (a plain CSV without units). ``fit``: the channel enters the
    alignment and the calibration; ``weight`` its weight there. ``tolerance``: the pass/fail
    limits (``nrmse``, ``r2``, ``rms`` in the display unit, ``peak_percent``) as (key, value)
    pairs; none: no verdict.
    """

    channel: str
    quantity: str
    corner: str | None = None
    axis: str | None = None
    node: str | None = None
    position: tuple[float, ...] | float | None = None
    member: tuple[str, str] | None = None
    angle_deg: float = 0.0
    facing: tuple[float, float, float] | None = None
    direction: str = "axial"
    gauge_factor: float | None = None
    logger_gauge_factor: float = 2.0
    sign: float = 1.0
    scale: float = 1.0
    offset: float = 0.0
    units: str | None = None
    fit: bool = True
    weight: float = 1.0
    tolerance: tuple[tuple[str, float], ...] = ()

    @property
    def label(self) -> str:
        where = self.corner or self.node or (f"{self.member[0]}-{self.member[1]}" if
                                             self.member else "")
        axis = f" {self.axis}" if self.axis else ""
        return f"{self.quantity}{axis}" + (f" {where}" if where else "")


@dataclass(frozen=True)
class TestSpec:
    """The test the log records, to recreate it: ``kind`` (:data:`TEST_KINDS`), the bump's
    ``height`` and ``length`` (m), the bumped ``corners`` (None: all), and the compared
    window length ``after`` (s after the rear wheels land); the twist rig's ``support``
    (spider: rigid suspension, or connectors: the suspension, as ``analyses/statics/twist.py``); the
    recreated turn's ``tyre`` (``manoeuvres/tyres/models.py``)."""

    kind: str = "bump"
    height: float = 0.0254
    length: float = 0.1016
    corners: tuple[str, ...] | None = None
    after: float = 0.3
    support: str = "spider"
    tyre: str = "connector"


@dataclass(frozen=True)
class ChannelMap:
    """The channel map: specs by channel name, the test, and the processing: the common
    ``rate`` (Hz), the low-pass ``cutoff`` (Hz) and filter ``order``, the largest time lag
    the alignment searches (``max_lag``, s)."""

    channels: tuple[ChannelSpec, ...]
    test: TestSpec = TestSpec()
    rate: float = 500.0
    cutoff: float = 40.0
    order: int = 4
    max_lag: float | None = None
    file: str = ""

    def of(self, quantity: str) -> tuple[ChannelSpec, ...]:
        return tuple(c for c in self.channels if c.quantity == quantity)
