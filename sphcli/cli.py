"""The ``sph`` command: one click group; each sub-command lives in its own module under ``sphcli/commands``.

A user's mistake (:class:`sphcli.errors.UserError`) is printed as one ``error:`` line with exit status 2 and no
traceback; a run that becomes unstable (:class:`sphcli.errors.SimulationError`) exits with status 3.
"""
from __future__ import annotations

import importlib
import sys

import click

from sphcli.errors import SimulationError, UserError

# Each module defines one or more click commands in a list called COMMANDS.
COMMAND_MODULES = [
    "sphcli.commands.gencase",
    "sphcli.commands.run",
    "sphcli.commands.validate",
    "sphcli.commands.bench",
    "sphcli.commands.measure",
    "sphcli.commands.analyse",
]


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="sphcli")
def cli():
    """sphcli: DualSPHysics-style SPH case runner (gencase -> run -> measure)."""


def _register():
    for name in COMMAND_MODULES:
        for cmd in importlib.import_module(name).COMMANDS:
            cli.add_command(cmd)


_register()


def main(argv=None):
    try:
        cli.main(args=argv, standalone_mode=False)
    except click.exceptions.Abort:
        click.echo("interrupted", err=True)
        sys.exit(130)
    except click.ClickException as exc:
        exc.show()
        sys.exit(exc.exit_code)
    except UserError as exc:
        click.echo(f"error: {exc.format()}", err=True)
        sys.exit(2)
    except SimulationError as exc:
        click.echo(f"simulation stopped: {exc}", err=True)
        sys.exit(3)
    except KeyboardInterrupt:
        click.echo("interrupted", err=True)
        sys.exit(130)
    sys.exit(0)


if __name__ == "__main__":
    main()
