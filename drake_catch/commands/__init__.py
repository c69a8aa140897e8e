"""The `drake-catch` command: every subcommand, in one package, at the top of the layers.

Each subcommand module declares its options and turns them into the typed request or
config of the library below (a Scenario, a CompareRequest, TrainingOptions, ...); no
argparse Namespace leaves this package. Bad input gets one line on stderr naming what
was wrong and what is allowed, and exit code 2; nothing is simulated before the input
has been checked.
"""

from drake_catch.commands.main import main

__all__ = ["main"]
