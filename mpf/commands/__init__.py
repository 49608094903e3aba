"""mpf's own subcommands (evaluate, replay, robot), one module each: ``HELP`` (str),
``add_arguments(parser)`` and ``run(args) -> int``. Installed packages add theirs through
the ``mpf.commands`` entry-point group (see mpf.cli)."""
