"""The simulator as a ROS 1 robot (``mpf sim-ros``): a Dingo with a RealSense on the
usual topics, plus ground truth, oracle detections and scoring of the follower."""
