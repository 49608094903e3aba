"""ROS 1 bags without ROS (rosbags): read frames with their odometry, detections and
ground truth (``BagFile``, ``BagFrames``); write bags atomically (``BagWriter``)."""
from mpf.backends.bag.frames import BagFrame, BagFrames, FrameTruth
from mpf.backends.bag.reader import BagFile
from mpf.backends.bag.writer import BagWriter

__all__ = ["BagFile", "BagFrame", "BagFrames", "BagWriter", "FrameTruth"]
