"""ROS 1 backend: the robot node (``mpf robot``) and its ROS-free parts.

``config`` (RobotNodeConfig), ``convert`` (message validation and conversion),
``loop`` (FollowLoop: the node's state and gated commands) and ``debug_image`` need no
ROS; ``node`` is the rospy node.
"""
