"""Scoring pipeline variants on recorded frames: the paper's precision measure, distance
error per 1 m bin, result files, and the open-loop replay that `mpf evaluate` and
`mpf replay` share (``mpf.evaluation.session.replay_bag``)."""
