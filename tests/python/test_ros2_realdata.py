"""The ROS 2 bags that ROS 2's own tools wrote (../shared/realdata/ros2bags, SOURCE.md there):
rosbag2's test bags (MCAP with zstd chunks and without; sqlite3 in the old schema and the new) for
what a user is told about a bag without point clouds or a topic of another type, and a
`ros2 bag record` MCAP of a depth camera (263 PointCloud2 messages, as its metadata.yaml counts
them), unpacked into a temporary folder."""

import os
import re
import tarfile

import numpy as np
import pytest
import yaml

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
    assert report["used_index"]  # rosbag2's writer leaves the MCAP summary: its chunk indexes are used
    # Two windows that split the recording at 5 s hold every message between them, each once.
    duration_s = 11862217148 * 1e-9  # the metadata's duration
    first = slipnav.read_cloud(str(folder), topic="/point_cloud", end_s=5.0, return_report=True)[1]
    rest = slipnav.read_cloud(str(folder), topic="/point_cloud", start_s=5.0 + 1e-9, return_report=True)[1]
    assert 0 < first["messages"] < 263 and first["messages"] + rest["messages"] == 263
    # at the camera's steady rate, the first 5 s hold their share of the messages, within a few
    assert abs(first["messages"] - 263 * 5.0 / duration_s) < 15
    # 31-43 k valid points a message (SOURCE.md), all finite and within the camera's reach
    assert 263 * 20_000 < len(points) < 263 * 44_000 and np.isfinite(points).all()
    assert np.abs(points).max() < 20.0
    done = run([cli, "segment", str(folder), "--topic", "/point_cloud", "--max-messages", "3", "--up", "auto",
                "-o", str(tmp_path / "camera.json")])
    assert done.returncode == 0, done.stderr
    assert "3 of the 263 messages on '/point_cloud'" in done.stderr


def listing(path):
    """The topics a bag without a PointCloud2 topic lists: {topic: type}."""
    with pytest.raises(slipnav.DataError) as e:
        slipnav.read_cloud(path)
    return dict(re.findall(r"(/[^ ,(\[]+) \[([^\]]+)\]", str(e.value)))


@pytest.mark.parametrize("folder", ["rosbag2_py/test/resources/{}/talker", "rosbag2_tests/resources/{}/cdr_test"])
def test_both_storages_list_the_topics_their_metadata_declares(folder):
    """The same recording in MCAP and in sqlite3 (the new schema): the folder, read through its
    metadata.yaml, lists the topics and types that rosbag2 wrote there."""
    found = {}
    for storage in ("mcap", "sqlite3"):
        path = os.path.join(REALDATA, "rosbag2_test_bags", folder.format(storage))
        with open(os.path.join(path, "metadata.yaml")) as f:
            meta = yaml.safe_load(f)["rosbag2_bagfile_information"]
        assert meta["storage_identifier"] == storage
        declared = {t["topic_metadata"]["name"]: t["topic_metadata"]["type"] for t in meta["topics_with_message_count"]}
        found[storage] = listing(path)
        assert found[storage] == declared
    assert found["mcap"] == found["sqlite3"]


def test_sqlite3_bag_of_the_old_schema():
    """ros2bag's empty bag: sqlite3 without the schema table (rosbag2 before Iron), no messages."""
    path = os.path.join(REALDATA, "rosbag2_test_bags", "ros2bag/test/resources/empty_bag")
    assert listing(path) == {"/rosout": "rcl_interfaces/msg/Log",
                             "/parameter_events": "rcl_interfaces/msg/ParameterEvent"}
    with pytest.raises(slipnav.DataError, match=r"empty_bag_0.db3: no messages on topic '/rosout'"):
        slipnav.read_cloud(os.path.join(path, "empty_bag_0.db3"), topic="/rosout")


def test_sqlite3_topic_of_another_type(cli):
    path = os.path.join(REALDATA, "rosbag2_test_bags", "rosbag2_py/test/resources/sqlite3/talker/talker.db3")
    done = run([cli, "segment", path, "--topic", "/topic", "-o", os.devnull])
    assert done.returncode == 1
    assert "talker.db3: topic '/topic' carries std_msgs/msg/String (cdr), not sensor_msgs/msg/PointCloud2" in done.stderr