"""The public API (``import chassisfe``) exports every study: the chassis studies, every
manoeuvre of the registry by its spec, and the design chain (load cases, strength,
optimisation), each resolving to the function or class the commands use."""

import chassisfe
from chassisfe.analyses.design import optimise
from chassisfe.analyses.loads import study as loads
from chassisfe.analyses.strength import study as strength
from chassisfe.manoeuvres import registry
from chassisfe.manoeuvres.simulate import simulate


def test_every_name_resolves():
    for name in chassisfe.__all__:
        assert getattr(chassisfe, name) is not None, name


def test_every_registered_manoeuvre_has_its_spec_in_the_api():
    exported = [getattr(chassisfe, n) for n in chassisfe.__all__]
    for spec in registry.MANOEUVRES.values():
        assert any(x is spec.options for x in exported), spec.name
    assert chassisfe.MANOEUVRES is registry.MANOEUVRES


def test_the_design_chain_is_the_commands_own():
    assert chassisfe.simulate is simulate
    assert chassisfe.loads is loads.run
    assert chassisfe.strength is strength.run
    assert chassisfe.optimise is optimise.run
