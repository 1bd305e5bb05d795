"""The filament-lab command line: every design subcommand exists, --help explains units."""

import pytest
from support import assert_one_line_error

COMMANDS = ("sim", "toy", "track", "calibrate", "reprocess", "compare", "sweep")


def test_help_lists_every_command_and_units(cli):
    proc = cli("--help")
    assert proc.returncode == 0
    for name in COMMANDS:
        assert name in proc.stdout
    assert "metres" in proc.stdout and "τ̃" in proc.stdout


@pytest.mark.parametrize("name", COMMANDS)
def test_every_design_command_is_built(cli, name):
    proc = cli(name, "--help")
    assert proc.returncode == 0 and "not yet" not in proc.stdout


def test_subcommand_help_explains_units(cli):
    assert "cells" in cli("toy", "--help").stdout
    assert "τ̃" in cli("sim", "--help").stdout and "metres" in cli("sim", "--help").stdout
    assert "1/s" in cli("reprocess", "--help").stdout


def test_unknown_arguments_are_one_line(cli):
    assert_one_line_error(cli("toy", "--bogus"))
