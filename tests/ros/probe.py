"""Test helper node: at given ROS (sim) times, publish std_msgs/Bool values or send
SIGTERM to a process; logs each action as "<ros time> <action>" lines, flushed.

    python -m tests.ros.probe --log FILE [--at T TOPIC true|false]... [--kill-at T PID]
"""
from __future__ import annotations

import argparse
import os
import signal
import time

import rospy
from std_msgs.msg import Bool


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--log", required=True)
    parser.add_argument("--at", nargs=3, action="append", default=[], metavar=("T", "TOPIC", "VALUE"))
    parser.add_argument("--kill-at", nargs=2, type=float, default=None, metavar=("T", "PID"))
    args = parser.parse_args()
    rospy.init_node("mpf_test_probe", disable_signals=True)
    actions = [(float(t), topic, value == "true") for t, topic, value in args.at]
    publishers = {topic: rospy.Publisher(topic, Bool, queue_size=1, latch=True) for _, topic, _ in actions}
    if args.kill_at is not None:
        actions.append((args.kill_at[0], "kill", int(args.kill_at[1])))
    with open(args.log, "w") as log:
        log.write(f"{rospy.get_time():.4f} start\n")
        log.flush()
        for t, what, value in sorted(actions, key=lambda a: a[0]):
            while rospy.get_time() < t and not rospy.is_shutdown():
                time.sleep(0.002)
            if what == "kill":
                os.kill(value, signal.SIGTERM)
            else:
                publishers[what].publish(Bool(value))
            log.write(f"{rospy.get_time():.4f} {what} {value}\n")
            log.flush()
        time.sleep(0.5)  # latched messages reach late subscribers
    rospy.signal_shutdown("done")


if __name__ == "__main__":
    main()
