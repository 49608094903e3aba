"""ROS 1 backend: the robot node (``mpf robot``) and its ROS-free parts.

``config`` (RobotNodeConfig), ``convert`` (message validation and conversion),
``loop`` (FollowLoop: the node's state and gated commands), ``debug_image`` and
``master`` (the commands' check for rospy and a running master) need no ROS to import;
``node`` is the rospy node.
"""
