"""The command line (typer): thin commands over the packages below; nothing imports `cli`.

`main` holds the app and the scenario and study commands, `runs` train / resume / eval / plot /
animate, `sweeps` the sweep commands and `baselines` the comparison commands.
"""

from colornav.cli.main import app

__all__ = ["app"]
