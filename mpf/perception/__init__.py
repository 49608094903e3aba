"""Robot-side perception: person detectors and appearance feature extractors.

Build them from config with ``mpf.perception.detector.make_detector`` and
``mpf.perception.features.make_feature_extractor``; CCF maps for the Koide baseline
come from ``mpf.perception.ccf.ccf_maps``.
"""
