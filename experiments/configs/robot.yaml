# mpf robot --config experiments/configs/robot.yaml
# The robot node on a Dingo with a RealSense D435i (realsense2_camera at 640x360 15 Hz).
# Every field is optional; these are the defaults unless noted. Field table: README.
# Topic names without a leading / resolve in the node's namespace (/cmd_vel at the root).
topics:
  image: camera/color/image_raw
  transport: raw                 # raw (sensor_msgs/Image) or compressed (<image>/compressed)
  camera_info: camera/color/camera_info
  odometry: odometry/filtered
  cmd_vel: cmd_vel
  e_stop: e_stop
  pause: mpf/pause
  target: mpf/target
  reid_state: mpf/reid_state
  debug_image: mpf/debug_image
frames:
  odom: odom
  optical: camera_color_optical_frame
safety:
  max_v: 0.8                     # m/s
  max_w: 1.0                     # rad/s
  max_acc_v: 1.0                 # m/s^2
  max_acc_w: 2.0                 # rad/s^2
  image_timeout: 0.25            # s without a processed frame -> zero command
  odom_timeout: 0.5              # s without odometry -> zero command
rate: 20.0                       # Hz of the /cmd_vel timer
pipeline: WIDTH_GRR
pipeline_config: null            # e.g. reference_controller.yaml (relative to this file)
# An external detector node publishing PointCloud2 rows (mpf.backends.topics.DETECTION_FIELDS)
# stamped like the image; null runs the pipeline's own detector (pipeline detector.kind: hog/yolox).
detections_topic: null
camera_mount: {x: 0.0, y: 0.0, z: 0.88, roll: 0.0, pitch: 0.0, yaw: 0.0}   # used without TF
mount_from_tf: true
tf_wait: 2.0
debug_image: false               # true: publish tracks and target drawn on the frame
seed: 0
