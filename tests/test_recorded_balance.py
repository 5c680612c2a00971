"""The recorded-balance invariant of a distilled instant (analyses/loads/distill.py): the
multibody solver's residual is judged against the car's weight when the instant's loads are
small, and a lost pickup load is refused all the same. Found on examples/deck_table, a car
made by ``chassisfe new``: ``loads --manoeuvres bump`` at the defaults stopped with 0.053 N
left at a quiet instant whose largest pickup load was 191 N (2.8e-4 of it, limit 1e-4)."""

import numpy as np
import pytest

from chassisfe.analyses.loads.distill import RECORDED_FORCE_LIMIT, check_recorded_balance
from chassisfe.assembly.loads import Balance
from chassisfe.errors import LoadBalanceError
from chassisfe.model.loadcases import LoadCase

WEIGHT = 2500.0                                     # N, a small car's weight
CASE = LoadCase("bump t=6.1947s", {"A": (191.0, 0.0, 0.0), "B": (-120.0, 0.0, 0.0)})


def _left(force_n: float) -> Balance:
    return Balance(CASE.name, np.array([force_n, 0.0, 0.0]), np.zeros(3), 191.0, 1.5)


def test_a_newton_sized_residual_at_a_quiet_instant_passes_against_the_weight():
    left = _left(0.0527)
    assert left.force_share > RECORDED_FORCE_LIMIT            # of the instant's 191 N
    with pytest.raises(LoadBalanceError, match="bump t=6.1947s"):
        check_recorded_balance(CASE, left, {"A", "B"})
    check_recorded_balance(CASE, left, {"A", "B"}, WEIGHT)    # 2e-5 of the weight


def test_a_lost_pickup_load_is_refused_against_the_weight_too():
    with pytest.raises(LoadBalanceError, match="missing or counted twice"):
        check_recorded_balance(CASE, _left(120.0), {"A", "B"}, WEIGHT)
