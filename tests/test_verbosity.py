"""-q and -v (issue 27 item 6): -q leaves errors only on stderr (the progress lines and log
messages go; a result the command prints on stdout stays), -v chassisfe's info and -vv its
debug, never the libraries' debug."""

import logging

from cli_runner import run_cli

from chassisfe.cli import configure_logging
from chassisfe.commands._common import console


def test_quiet_prints_errors_only(tmp_path):
    args = ["check", "tests/data/box_vehicle", "--out", str(tmp_path / "a")]
    loud = run_cli(args)
    assert "reading" in loud.stderr or loud.stderr.strip()
    quiet = run_cli(["-q", *args[:-1], str(tmp_path / "b")])
    assert quiet.stderr.strip() == "" and (tmp_path / "b").is_dir()
    bad = run_cli(["-q", "laminate", "[0/91x]_S"], code=2)
    assert bad.stderr.startswith("error:") and len(bad.stderr.strip().splitlines()) == 1


def test_verbosity_is_chassisfe_only():
    try:
        for verbose, own in ((0, logging.WARNING), (1, logging.INFO), (2, logging.DEBUG)):
            configure_logging(verbose)
            assert logging.getLogger("chassisfe.analyses.loads.study").getEffectiveLevel() == own
            for library in ("distributed", "matplotlib", "asyncio"):
                assert logging.getLogger(library).getEffectiveLevel() == logging.WARNING
        configure_logging(quiet=True)
        assert logging.getLogger("chassisfe").getEffectiveLevel() == logging.ERROR
        assert logging.getLogger("distributed").getEffectiveLevel() == logging.ERROR
        assert console.quiet
    finally:
        configure_logging()
    assert not console.quiet
