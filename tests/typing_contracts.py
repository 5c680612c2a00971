"""What mypy checks of the contracts (``.ci/run``: ``mypy``, files in pyproject.toml): every
manoeuvre spec and every contract object the runner runs is a ``Manoeuvre``, every tyre model
a ``TyreModel``, every tyre on wheels a ``WheelTyre`` and every tyre law a ``TyreLaw``
(structurally: the Protocols of manoeuvres/contract.py, manoeuvres/tyres/models.py and
model/tyre_law.py). Not a test module: nothing here
runs."""

from chassisfe.manoeuvres.braking import BrakingOptions
from chassisfe.manoeuvres.bump import BumpOptions
from chassisfe.manoeuvres.connector_turn import ConnectorTurn
from chassisfe.manoeuvres.contract import Manoeuvre
from chassisfe.manoeuvres.launch import LaunchOptions
from chassisfe.manoeuvres.skidpad import BrakingInTurnOptions, SkidpadOptions
from chassisfe.manoeuvres.speed_step import SpeedStep
from chassisfe.manoeuvres.tyres.models import (ConnectorTyre, RollingTyre, SlipTyre, TyreModel,
                                               WheelTyre)
from chassisfe.manoeuvres.wheel_turn import WheelTurn
from chassisfe.model.tyre import MagicFormulaTyre
from chassisfe.model.tyre_law import TyreLaw


def bump(m: BumpOptions) -> Manoeuvre:
    return m


def speed_step(m: SpeedStep) -> Manoeuvre:
    return m


def braking(m: BrakingOptions) -> Manoeuvre:
    return m


def launch(m: LaunchOptions) -> Manoeuvre:
    return m


def skidpad(m: SkidpadOptions) -> Manoeuvre:
    return m


def braking_in_turn(m: BrakingInTurnOptions) -> Manoeuvre:
    return m


def connector_turn(m: ConnectorTurn) -> Manoeuvre:
    return m


def wheel_turn(m: WheelTurn) -> Manoeuvre:
    return m


def connector_tyre(t: ConnectorTyre) -> TyreModel:
    return t


def rolling_tyre(t: RollingTyre) -> WheelTyre:
    return t


def slip_tyre(t: SlipTyre) -> WheelTyre:
    return t


def magic_formula(t: MagicFormulaTyre) -> TyreLaw:
    return t
