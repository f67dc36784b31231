"""Subcommands of the ``amos`` command line."""
