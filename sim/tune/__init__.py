"""Controller (and any pipeline parameter) tuning with Optuna: ``mpf tune``.

space: the parameter-range file; objective: the episode cost and the episodes
(state or full mode); study: the persistent, resumable, multi-process study;
report: held-out comparison, best config file, summary and plot.
"""
