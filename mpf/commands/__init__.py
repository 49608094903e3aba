"""Subcommands of ``mpf`` beyond run/bench/tune/regress (see mpf.cli.COMMAND_MODULES)."""
