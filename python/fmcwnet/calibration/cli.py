"""Subcommands."""

import argparse


def register(sub: "argparse._SubParsersAction") -> None:
    """Add this concept's subcommands to the ``fmcwnet`` parser."""
