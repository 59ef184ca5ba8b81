"""ROS 2 bags in MCAP. Bags written here from the MCAP specification (mcap.dev/spec) and the CDR
encoding of sensor_msgs/msg/PointCloud2, by an encoder of their own, with known clouds: every
point must come back exactly, in every chunk compression and both CDR byte orders; a bag cut off
mid-recording reads up to its last whole message, with a warning. (The bags ROS 2's own tools
wrote are read in test_ros2_realdata.py.)"""

import os
import struct

import lz4.frame
import numpy as np
import pytest
import zstandard

import slipnav
from conftest import run

MAGIC = b"\x89MCAP0\r\n"
POINTCLOUD2 = "sensor_msgs/msg/PointCloud2"


class CdrWriter:
    """XCDR1 as ROS 2 writes it: an encapsulation header, then each field aligned to its size."""

    def __init__(self, big_endian):
        self.order = ">" if big_endian else "<"
        self.body = bytearray()
        self.head = b"\x00\x00\x00\x00" if big_endian else b"\x00\x01\x00\x00"

    def align(self, n):
        self.body += b"\x00" * (-len(self.body) % n)

    def u8(self, v):
        self.body += struct.pack("B", v)

    def u32(self, v, fmt="I"):
        self.align(4)
        self.body += struct.pack(self.order + fmt, v)

    def string(self, s):
        b = s.encode() + b"\x00"
        self.u32(len(b))
        self.body += b

    def bytes(self, b):
        self.u32(len(b))
        self.body += b

    def done(self, trailing_padding=0):
        return self.head + bytes(self.body) + b"\x00" * trailing_padding


def pointcloud2(points, stamp_s, big_endian_cdr=False):
    """x y z float32 and 4 bytes of padding a point (point_step 16), one row, as depth cameras send."""
    c = CdrWriter(big_endian_cdr)
    c.u32(int(stamp_s), "i")
    c.u32(0)
    c.string("camera")
    c.u32(1)
    c.u32(len(points))
    c.u32(3)
    for k, name in enumerate("xyz"):
        c.string(name)
        c.u32(4 * k)
        c.u8(7)  # FLOAT32
        c.u32(1)
    c.u8(0)  # the data is little-endian
    c.u32(16)
    c.u32(16 * len(points))
    data = np.zeros((len(points), 4), dtype="<f4")
    data[:, :3] = points
    c.bytes(data.tobytes())
    c.u8(1)  # is_dense
    return c.done(trailing_padding=3)


def record(op, body):
    return struct.pack("<BQ", op, len(body)) + body


def mstr(s):
    b = s.encode()
    return struct.pack("<I", len(b)) + b


def schema(sid, name):
    return record(0x03, struct.pack("<H", sid) + mstr(name) + mstr("ros2msg") + mstr("# definition"))


def channel(cid, sid, topic):
    return record(0x04, struct.pack("<HH", cid, sid) + mstr(topic) + mstr("cdr") + struct.pack("<I", 0))


def message(cid, seq, t_ns, data):
    return record(0x05, struct.pack("<HIQQ", cid, seq, t_ns, t_ns) + data)


def write_mcap(path, clouds, compression=None, big_endian_cdr=False, other_topic=True):
    """`clouds` on /points (one message each, 1 s apart); compression None: records at the top
    level, else one chunk a message compressed with "", "lz4" or "zstd"."""
    out = bytearray(MAGIC)
    out += record(0x01, mstr("ros2") + mstr("slipnav test writer"))
    decl = schema(1, POINTCLOUD2) + channel(1, 1, "/points")
    if other_topic:
        decl += schema(2, "std_msgs/msg/String") + channel(2, 2, "/chatter")
    out += decl if compression is None else b""
    for k, pts in enumerate(clouds):
        recs = message(1, k, (1 + k) * 10**9, pointcloud2(pts, 1 + k, big_endian_cdr))
        if other_topic:
            recs += message(2, k, (1 + k) * 10**9, b"\x00\x01\x00\x00" + struct.pack("<I", 3) + b"hi\x00")
        if compression is None:
            out += recs
            continue
        if k == 0:
            recs = decl + recs
        packed = {"": bytes(recs), "lz4": lz4.frame.compress(bytes(recs)),
                  "zstd": zstandard.ZstdCompressor().compress(bytes(recs))}[compression]
        out += record(0x06, struct.pack("<QQQI", k * 10**9, (k + 1) * 10**9, len(recs), 0) + mstr(compression)
                      + struct.pack("<Q", len(packed)) + packed)
    out += record(0x0F, struct.pack("<I", 0))
    out += record(0x02, struct.pack("<QQI", 0, 0, 0)) + MAGIC
    with open(path, "wb") as f:
        f.write(out)
    return str(path)


def clouds(n=3, seed=5):
    rng = np.random.default_rng(seed)
    return [rng.uniform(-5, 5, size=(200 + 50 * k, 3)).astype(np.float32) for k in range(n)]


@pytest.mark.parametrize("compression", [None, "", "lz4", "zstd"])
@pytest.mark.parametrize("big_endian_cdr", [False, True])
def test_every_point_decoded_exactly(tmp_path, compression, big_endian_cdr):
    cs = clouds()
    bag = write_mcap(tmp_path / "b.mcap", cs, compression, big_endian_cdr)
    points, report = slipnav.read_cloud(bag, topic="/points", return_report=True)
    np.testing.assert_array_equal(points, np.concatenate(cs))
    assert report["format"] == "mcap" and report["messages"] == 3 and report["messages_in_topic"] == 3
    first, report = slipnav.read_cloud(bag, topic="/points", max_messages=1, return_report=True)
    np.testing.assert_array_equal(first, cs[0])
    assert report["messages"] == 1 and report["messages_in_topic"] == 3


def test_missing_and_mistyped_topics_list_the_clouds(tmp_path):
    bag = write_mcap(tmp_path / "b.mcap", clouds(), "zstd")
    with pytest.raises(slipnav.DataError, match=r"b.mcap: a bag needs a topic \(--topic NAME\); "
                                                r"the bag's PointCloud2 topics: /points \(3 messages\)"):
        slipnav.read_cloud(bag)
    with pytest.raises(slipnav.DataError, match=r"no messages on topic '/velodyne_points'; the bag's PointCloud2 "
                                                r"topics: /points \(3 messages\)"):
        slipnav.read_cloud(bag, topic="/velodyne_points")
    with pytest.raises(slipnav.DataError, match=r"topic '/chatter' carries std_msgs/msg/String \(cdr\), not "
                                                r"sensor_msgs/msg/PointCloud2"):
        slipnav.read_cloud(bag, topic="/chatter")


def test_a_bag_cut_off_reads_to_its_last_whole_message(tmp_path):
    cs = clouds()
    full = write_mcap(tmp_path / "full.mcap", cs, None, other_topic=False)
    with open(full, "rb") as f:
        data = f.read()
    third = data.rfind(struct.pack("<B", 0x05))  # the last message record starts here
    cut = tmp_path / "cut.mcap"
    with open(cut, "wb") as f:
        f.write(data[:third + 100])
    points, report = slipnav.read_cloud(str(cut), topic="/points", return_report=True)
    np.testing.assert_array_equal(points, np.concatenate(cs[:2]))
    assert any("cut off" in w for w in report["warnings"])


def test_corrupt_lengths_are_refused(tmp_path):
    bag = write_mcap(tmp_path / "b.mcap", clouds(1), "zstd")
    with open(bag, "rb") as f:
        data = bytearray(f.read())
    at = data.find(struct.pack("<B", 0x06))  # the chunk: declare 2 GiB uncompressed
    struct.pack_into("<Q", data, at + 1 + 8 + 16, 2**31)
    with open(tmp_path / "huge.mcap", "wb") as f:
        f.write(data)
    with pytest.raises(slipnav.DataError, match="huge.mcap: corrupt MCAP chunk: 2147483648 bytes uncompressed"):
        slipnav.read_cloud(str(tmp_path / "huge.mcap"), topic="/points")
    with open(tmp_path / "not.mcap", "wb") as f:
        f.write(b"hello")
    with pytest.raises(slipnav.DataError, match="not.mcap: not an MCAP file"):
        slipnav.read_cloud(str(tmp_path / "not.mcap"), topic="/points")


def test_a_split_bag_folder_reads_its_files_in_order(tmp_path, cli):
    cs = clouds(4)
    folder = tmp_path / "drive"
    folder.mkdir()
    write_mcap(folder / "drive_0.mcap", cs[:2], "lz4")
    write_mcap(folder / "drive_1.mcap", cs[2:], "zstd")
    with open(folder / "metadata.yaml", "w") as f:
        f.write("rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n"
                "  relative_file_paths:\n    - drive_0.mcap\n    - drive_1.mcap\n")
    points = slipnav.read_cloud(str(folder), topic="/points")
    np.testing.assert_array_equal(points, np.concatenate(cs))
    done = run([cli, "segment", str(folder), "--topic", "/nothing", "-o", str(tmp_path / "m.json")])
    assert done.returncode == 1 and "/points (4 messages)" in done.stderr
