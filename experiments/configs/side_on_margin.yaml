# The stopping caps' range margin for a person seen side-on: her box is about as wide as
# her body is deep, where the width model assumes 0.55 m. A slim adult's chest is about
# 0.26 m deep, so her width range can read up to 0.55 / 0.26 = 2.1x her true range; with
# the margins 1.1 the caps take everyone, the target too, to be x / 2.1 ahead, so the
# robot stops about 0.65 x 2.1 = 1.4 m (estimated) behind her whatever `distance` says.
# (In the simulator a mesh figure turned side-on 0.88 m from the camera showed a 148 px
# true box, 155 px as detected: 0.28-0.30 m, 1.9x.) Departs from the default range_margin
# (0.0; others_range_margin is 1.1 by default); see docs/pipeline.md.
# Use: mpf run SCENARIO --pipeline WIDTH_GRR --config experiments/configs/side_on_margin.yaml
controller:
  range_margin: 1.1
  others_range_margin: 1.1
