"""`python -m magspring`: the command line, as the `magspring` script runs it."""

from magspring.cli import main

main()
