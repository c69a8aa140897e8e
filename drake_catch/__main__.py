"""`python -m drake_catch ...`: the `drake-catch` command."""

import sys

from drake_catch.commands import main

sys.exit(main())
