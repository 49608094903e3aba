"""Training the sim_reid descriptor (torch): data, augmentation, losses, loop, ONNX export.

Needs torch (and onnx for the export); nothing in the robot-side pipeline imports it.
"""
