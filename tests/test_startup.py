"""Start-up (issues 26 item 6, 28 item 1): ``import chassisfe`` imports none of the heavy
libraries; the public API is resolved on first use."""

import subprocess
import sys

HEAVY = ("exudyn", "xarray", "matplotlib", "scipy", "dask", "plotly")


def _imported(code: str) -> set[str]:
    out = subprocess.run([sys.executable, "-c", code + "\nimport sys\nprint(' '.join(sorted("
                          "{m.split('.')[0] for m in sys.modules})))"],
                         capture_output=True, text=True, check=True)
    return set(out.stdout.split())


def test_import_chassisfe_is_light():
    assert not _imported("import chassisfe") & set(HEAVY)


def test_public_api_resolves_on_use():
    import chassisfe

    assert chassisfe.load_vehicle.__module__ == "chassisfe.io.vehicle_folder"
    assert set(chassisfe.__all__) <= set(dir(chassisfe))
    try:
        chassisfe.no_such_thing
    except AttributeError as e:
        assert "no_such_thing" in str(e)
    else:
        raise AssertionError("an unknown attribute must raise AttributeError")
