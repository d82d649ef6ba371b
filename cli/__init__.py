"""The `wavelander` command line, installed as wavelander.cli."""
