# Every detection no confirmed track took caps the speed too (mpf.tracker.unclaimed):
# `mpf run SCENE --pipeline WIDTH_GRR --config experiments/configs/unclaimed_caps.yaml`.
unclaimed_caps: true
