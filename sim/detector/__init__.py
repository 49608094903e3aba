"""The simulator's person detector: ground-truth boxes with a real detector's errors."""
from sim.detector.config import DetectorNoise
from sim.detector.oracle import OracleDetector
from sim.detector.truth import FrameTruth

__all__ = ["DetectorNoise", "FrameTruth", "OracleDetector"]
