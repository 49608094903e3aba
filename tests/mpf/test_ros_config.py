"""The robot node's config file: defaults, the example file, overrides and errors."""
import pytest

from mpf.backends.ros.config import RobotNodeConfig, load_robot_config, with_overrides
from mpf.camera import CameraMount
from mpf.configio import ConfigError
from mpf.safety import SafetyConfig

ROOT = __import__("pathlib").Path(__file__).parents[2]


def test_defaults_are_the_dingo_with_a_realsense():
    cfg = load_robot_config(None)
    assert cfg.topics.image == "camera/color/image_raw" and cfg.topics.odometry == "odometry/filtered"
    assert cfg.topics.image_topic() == "camera/color/image_raw"
    assert cfg.safety == SafetyConfig() and (cfg.safety.max_v, cfg.safety.max_w) == (0.8, 1.0)
    assert cfg.camera_mount == CameraMount(z=0.88) and cfg.detections_topic is None
    assert cfg.pipeline == "WIDTH_GRR" and cfg.pipeline_config is None


def test_the_example_config_spells_out_the_defaults():
    assert load_robot_config(ROOT / "experiments" / "configs" / "robot.yaml") == RobotNodeConfig()


def test_fields_override_and_the_pipeline_config_is_found_next_to_the_file(tmp_path):
    (tmp_path / "pipe.yaml").write_text("controller: {distance: 1.2}\n")
    path = tmp_path / "robot.yaml"
    path.write_text("topics: {transport: compressed}\nsafety: {max_v: 0.5}\n"
                    "detections_topic: /detector/people\npipeline_config: pipe.yaml\n"
                    "camera_mount: {z: 0.5, pitch: 0.1}\n")
    cfg = load_robot_config(path)
    assert cfg.topics.image_topic() == "camera/color/image_raw/compressed"
    assert cfg.safety.max_v == 0.5 and cfg.safety.max_w == 1.0
    assert cfg.detections_topic == "/detector/people"
    assert cfg.pipeline_config == str(tmp_path / "pipe.yaml")
    assert cfg.camera_mount == CameraMount(z=0.5, pitch=0.1)


@pytest.mark.parametrize("text, where", [
    ("safety: {max_v: 2.0}\n", "safety.max_v"),
    ("rate: 1000\n", "rate"),
    ("topics: {transport: theora}\n", "topics.transport"),
    ("detection_topic: /x\n", "detection_topic"),
    ("pipeline_config: missing.yaml\n", "pipeline_config"),
    ("- a list\n", "mapping"),
])
def test_bad_fields_name_the_file_and_the_field(tmp_path, text, where):
    path = tmp_path / "robot.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as err:
        load_robot_config(path)
    assert str(path) in str(err.value) and where in str(err.value)


def test_the_config_parameter_overrides_the_file_field_by_field(tmp_path):
    (tmp_path / "pipe.yaml").write_text("controller: {distance: 1.2}\n")
    base = load_robot_config(None)
    cfg = with_overrides(base, {"safety": {"max_v": 0.5}, "detections_topic": "/mpf/detections",
                                "pipeline_config": str(tmp_path / "pipe.yaml")}, "/mpf_robot/config")
    assert cfg.safety.max_v == 0.5 and cfg.safety.max_w == base.safety.max_w
    assert cfg.detections_topic == "/mpf/detections" and cfg.topics == base.topics
    assert cfg.pipeline_config == str(tmp_path / "pipe.yaml")
    assert with_overrides(base, None, "/mpf_robot/config") is base


@pytest.mark.parametrize("params, where", [
    ({"rate": 1000}, "/mpf_robot/config: rate"),
    ({"topics": {"cmd_vel": "bad name"}}, "/mpf_robot/config: topics: cmd_vel"),
    ({"detections_topic": "2people"}, "detections_topic: '2people'"),
    ({"pipeline_config": "/no/such.yaml"}, "/mpf_robot/config: pipeline_config"),
    ("rate: 10", "/mpf_robot/config: expected a dict"),
])
def test_a_bad_config_parameter_names_the_parameter_and_the_field(params, where):
    with pytest.raises(ConfigError) as err:
        with_overrides(RobotNodeConfig(), params, "/mpf_robot/config")
    assert where in str(err.value) and "\n" not in str(err.value)


def test_the_cli_reports_a_bad_config_in_one_line(tmp_path, capsys):
    from mpf.cli import main

    path = tmp_path / "robot.yaml"
    path.write_text("pipeline: NOT_A_VARIANT\n")
    assert main(["robot", "--config", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "NOT_A_VARIANT" in err


def test_the_cli_says_when_no_ros_master_answers(monkeypatch, capsys):
    pytest.importorskip("rosgraph", reason="ROS 1 is not installed (Debian: python3-rosgraph)")
    from mpf.cli import main
    from tests.ros.conftest import free_port

    monkeypatch.setenv("ROS_MASTER_URI", f"http://127.0.0.1:{free_port()}")
    assert main(["robot"]) == 2
    assert "no ROS master" in capsys.readouterr().err
