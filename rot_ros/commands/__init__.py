"""Subcommands of the ``rot`` command line, one module each."""
