"""People trackers of the MPF pipeline: width-based (the paper's) and height-based (Koide et al.)."""
from mpf.tracker.height import HeightTracker, HeightTrackerConfig
from mpf.tracker.track import Track, track_in_base
from mpf.tracker.width import WidthTracker, WidthTrackerConfig

__all__ = ["HeightTracker", "HeightTrackerConfig", "Track", "WidthTracker",
           "WidthTrackerConfig", "track_in_base"]
