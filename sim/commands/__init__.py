"""The simulator's subcommands of ``mpf`` (run, bench, tune, regress, record, sim-ros,
train-descriptor), one module each: ``HELP`` (str), ``add_arguments(parser)`` and
``run(args) -> int``. pyproject.toml names them in the ``mpf.commands`` entry-point
group, through which mpf.cli finds them; their top level imports only the standard
library and mpf.configio, so building the parser stays cheap and needs no simulator."""
