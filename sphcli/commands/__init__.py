"""The ``sph`` sub-commands, one module each, imported only when the command is used.

``sph run`` should not pay for the imports of ``sph analyse`` (scipy.signal, scipy.stats: about 2 s of a 4 s
start on 2 cores), so the group knows each command's module by name and imports it on first use.
A new command: write its module with a ``COMMANDS`` list of click commands and add its names here.
"""
from __future__ import annotations

import importlib

import click

# command name -> module whose COMMANDS list defines it
COMMAND_MODULES = {
    "gencase": "sphcli.commands.gencase",
    "run": "sphcli.commands.run",
    "measure": "sphcli.commands.measure",
    "gauge": "sphcli.commands.measure",
    "partvtk": "sphcli.commands.measure",
    "analyse": "sphcli.commands.analyse",
    "validate": "sphcli.commands.validate",
    "bench": "sphcli.commands.bench",
    "sweep": "sphcli.commands.sweep",
}


class LazyGroup(click.Group):
    """A click group that imports a sub-command's module when the sub-command is looked up."""

    def list_commands(self, ctx):
        return sorted(set(COMMAND_MODULES) | set(self.commands))

    def get_command(self, ctx, name):
        if name not in self.commands and name in COMMAND_MODULES:
            for cmd in importlib.import_module(COMMAND_MODULES[name]).COMMANDS:
                self.add_command(cmd)
        return self.commands.get(name)
