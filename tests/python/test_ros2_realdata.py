"""The ROS 2 bags that ROS 2's own tools wrote (../shared/realdata/ros2bags, SOURCE.md there):
rosbag2's test bags (MCAP with zstd chunks and without) for what a user is told about a bag without
point clouds or a topic of another type, and a `ros2 bag record` MCAP of a depth camera (263
PointCloud2 messages, as its metadata.yaml counts them), unpacked into a temporary folder."""

import os
import tarfile

import numpy as np
import pytest

import slipnav
from conftest import run

REALDATA = os.path.join(os.environ["SLIPNAV_REALDATA"], "ros2bags")


@pytest.mark.parametrize("bag", ["rosbag2_py/test/resources/mcap/talker/talker.mcap",
                                 "rosbag2_tests/resources/mcap/cdr_test/cdr_test_0.mcap",
                                 "rosbag2_cpp/test/rosbag2_cpp/bags/topics_and_services.mcap"])
def test_rosbag2_test_bags_say_what_they_hold(bag):
    path = os.path.join(REALDATA, "rosbag2_test_bags", bag)
    with pytest.raises(slipnav.DataError, match=r"a bag needs a topic .*the bag has no PointCloud2 topic \(/"):
        slipnav.read_cloud(path)


def test_rosbag2_talker_topic_of_another_type():
    path = os.path.join(REALDATA, "rosbag2_test_bags", "rosbag2_py/test/resources/mcap/talker/talker.mcap")
    with pytest.raises(slipnav.DataError, match=r"topic '/topic' carries std_msgs/msg/String \(cdr\)"):
        slipnav.read_cloud(path, topic="/topic")


def test_ros2_bag_record_of_a_depth_camera(tmp_path, cli):
    with tarfile.open(os.path.join(REALDATA, "pct_tutorial_d435", "rosbag2_2023_08_05-16_08_51.tar.xz")) as t:
        t.extractall(tmp_path)
    folder = tmp_path / "rosbag2_2023_08_05-16_08_51"
    with open(os.path.join(REALDATA, "pct_tutorial_d435", "metadata.yaml")) as f:
        meta = f.read()
    assert "message_count: 263" in meta
    points, report = slipnav.read_cloud(str(folder), topic="/point_cloud", return_report=True)
    assert report["messages"] == 263 and report["messages_in_topic"] == 263
    # 31-43 k valid points a message (SOURCE.md), all finite and within the camera's reach
    assert 263 * 20_000 < len(points) < 263 * 44_000 and np.isfinite(points).all()
    assert np.abs(points).max() < 20.0
    done = run([cli, "segment", str(folder), "--topic", "/point_cloud", "--max-messages", "3", "--up", "auto",
                "-o", str(tmp_path / "camera.json")])
    assert done.returncode == 0, done.stderr
    assert "3 of the 263 messages on '/point_cloud'" in done.stderr


@pytest.mark.parametrize("bag", ["rosbag2_tests/resources/sqlite3/cdr_test",
                                 "rosbag2_tests/resources/sqlite3/cdr_test/cdr_test_0.db3"])
def test_sqlite3_bags_are_told_to_convert(bag):
    with pytest.raises(slipnav.DataError, match=r"ROS 2 bags are read in MCAP \(convert with `ros2 bag convert`\)"):
        slipnav.read_cloud(os.path.join(REALDATA, "rosbag2_test_bags", bag), topic="/test_topic")
