"""Subcommands of the ``tracksusp`` CLI, one module each (see :mod:`tracksusp.cli`)."""
