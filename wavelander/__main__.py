"""`python -m wavelander`: the same command line as the `wavelander` console script."""

from wavelander.cli.main import main

main()
