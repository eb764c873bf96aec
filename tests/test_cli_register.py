"""The CLI imports only the module of the command it runs (cli/app.py ``_register``), and the map is complete."""

from __future__ import annotations

import subprocess
import sys

from magspring.cli import app as cli_app


def test_command_map_names_every_command_and_its_module():
    cli_app._register(None)  # all of them
    got = {c.name: c.callback.__module__ for c in cli_app.app.registered_commands}
    assert set(got) == set(cli_app.COMMAND_MODULES)
    for name, mod in got.items():
        assert mod == f"magspring.cli.{cli_app.COMMAND_MODULES[name]}", name


def test_a_command_imports_only_its_own_module():
    code = ("import sys; from magspring.cli.app import main; main(['force', '--help']); "
            "print(sorted(m for m in sys.modules if m.startswith('magspring.cli.')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    loaded = out.strip().splitlines()[-1]
    assert "magspring.cli.spring'" in loaded
    for other in ("compare", "design", "sweep", "trip", "reproduce", "frf", "road"):
        assert f"magspring.cli.{other}'" not in loaded, (other, loaded)
