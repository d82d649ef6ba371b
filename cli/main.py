"""Entry point placeholder."""


def main() -> None:
    """Run the wavelander CLI."""
