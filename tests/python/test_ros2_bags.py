"""ROS 2 bags in MCAP and sqlite3. Bags written here from the MCAP specification (mcap.dev/spec),
rosbag2's sqlite3 schemas (through Python's sqlite3) and the CDR encoding of
sensor_msgs/msg/PointCloud2 and tf2_msgs/msg/TFMessage, by encoders of their own, with known
clouds: every point must come back exactly, in every chunk compression, both CDR byte orders and
both sqlite3 schemas; an MCAP summary's index is used and skips what it may; a window of recording
time picks its messages; the bag's /tf brings a moving sensor's clouds into the fixed frame; a bag
cut off mid-recording reads up to its last whole message, with a warning. (The bags ROS 2's own
tools wrote are read in test_ros2_realdata.py.)"""

import os
import sqlite3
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

    def f64(self, v):
        self.align(8)
        self.body += struct.pack(self.order + "d", v)

    def string(self, s):
        b = s.encode() + b"\x00"
        self.u32(len(b))
        self.body += b

    def bytes(self, b):
        self.u32(len(b))
        self.body += b

    def done(self, trailing_padding=0):
        return self.head + bytes(self.body) + b"\x00" * trailing_padding


def pointcloud2(points, stamp_s, big_endian_cdr=False, frame="camera"):
    """x y z float32 and 4 bytes of padding a point (point_step 16), one row, as depth cameras send."""
    c = CdrWriter(big_endian_cdr)
    sec = int(np.floor(stamp_s))
    c.u32(sec, "i")
    c.u32(int(round((stamp_s - sec) * 1e9)))
    c.string(frame)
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


# Bags of any storage from a list of messages (topic, type, recording time [ns], CDR bytes).

def compress(data, compression):
    return {"": data, "lz4": lz4.frame.compress(data), "zstd": zstandard.ZstdCompressor().compress(data)}[compression]


def write_indexed_mcap(path, msgs, compression="zstd", summary=True, corrupt_topic=None):
    """Each message in its own chunk, followed by its message index; with `summary`, the summary
    section (schemas, channels, statistics, one chunk index a chunk) that rosbag2's writer leaves.
    `corrupt_topic`: the chunks of that topic hold bytes that do not decompress."""
    topics = {}
    for topic, typ, _, _ in msgs:
        topics.setdefault(topic, typ)
    ids = {topic: k + 1 for k, topic in enumerate(topics)}
    decl = b"".join(schema(ids[t], typ) + channel(ids[t], ids[t], t) for t, typ in topics.items())
    out = bytearray(MAGIC) + record(0x01, mstr("ros2") + mstr("slipnav test writer")) + decl
    chunk_indexes, counts = b"", {}
    for seq, (topic, _, t, data) in enumerate(msgs):
        cid = ids[topic]
        recs = message(cid, seq, t, data)
        packed = compress(recs, compression) if topic != corrupt_topic else b"\x28\xb5\x2f\xfd broken"
        chunk_at = len(out)
        out += record(0x06, struct.pack("<QQQI", t, t, len(recs), 0) + mstr(compression)
                      + struct.pack("<Q", len(packed)) + packed)
        chunk_len, index_at = len(out) - chunk_at, len(out)
        out += record(0x07, struct.pack("<HI", cid, 16) + struct.pack("<QQ", t, 0))
        chunk_indexes += record(0x08, struct.pack("<QQQQ", t, t, chunk_at, chunk_len) + struct.pack("<IHQ", 10, cid, index_at)
                                + struct.pack("<Q", len(out) - index_at) + mstr(compression)
                                + struct.pack("<QQ", len(packed), len(recs)))
        counts[cid] = counts.get(cid, 0) + 1
    out += record(0x0F, struct.pack("<I", 0))
    summary_at = len(out) if summary else 0
    if summary:
        times = [t for _, _, t, _ in msgs]
        stats = struct.pack("<QHIIIIQQ", len(msgs), len(topics), len(topics), 0, 0, len(msgs), min(times), max(times))
        stats += struct.pack("<I", 10 * len(counts)) + b"".join(struct.pack("<HQ", c, n) for c, n in counts.items())
        out += decl + record(0x0B, stats) + chunk_indexes
    out += record(0x02, struct.pack("<QQI", summary_at, 0, 0)) + MAGIC
    with open(path, "wb") as f:
        f.write(out)
    return str(path)


def write_db3(path, msgs, schema_version):
    """rosbag2's sqlite3 storage: schema 4 (Iron and later: the schema, metadata and
    message_definitions tables, a type_description_hash a topic) or the schema before it (Foxy to
    Humble: topics and messages only)."""
    db = sqlite3.connect(str(path))
    if schema_version == 4:
        db.execute("CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL)")
        db.execute("INSERT INTO schema VALUES (4, 'rolling')")
        db.execute("CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,"
                   "metadata TEXT NOT NULL)")
        db.execute("CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
                   "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL,"
                   "type_description_hash TEXT NOT NULL)")
    else:
        db.execute("CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
                   "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL)")
    db.execute("CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,timestamp INTEGER NOT NULL, "
               "data BLOB NOT NULL)")
    db.execute("CREATE INDEX timestamp_idx ON messages (timestamp ASC)")
    ids = {}
    for topic, typ, _, _ in msgs:
        if topic not in ids:
            ids[topic] = len(ids) + 1
            extra = ", ''" if schema_version == 4 else ""
            db.execute(f"INSERT INTO topics VALUES (?, ?, ?, 'cdr', ''{extra})", (ids[topic], topic, typ))
    # rows in an order other than time's: the reader orders them by their timestamp
    for topic, _, t, data in sorted(msgs, key=lambda m: -m[2]):
        db.execute("INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)", (ids[topic], t, data))
    db.commit()
    db.close()
    return str(path)


STORAGES = ["mcap-scanned", "mcap-indexed", "sqlite3", "sqlite3-before-iron"]


def write_bag(folder, storage, msgs, **kw):
    if storage == "mcap-scanned":
        return write_indexed_mcap(folder / "b.mcap", msgs, summary=False, **kw)
    if storage == "mcap-indexed":
        return write_indexed_mcap(folder / "b.mcap", msgs, **kw)
    return write_db3(folder / "b.db3", msgs, 4 if storage == "sqlite3" else 3)


def cloud_messages(cs, big_endian_cdr=False):
    """`cs` on /points 1 s apart from t = 1 s, a /chatter string beside each."""
    msgs = []
    for k, pts in enumerate(cs):
        t = (1 + k) * 10**9
        msgs.append(("/points", POINTCLOUD2, t, pointcloud2(pts, 1 + k, big_endian_cdr)))
        msgs.append(("/chatter", "std_msgs/msg/String", t + 1000, b"\x00\x01\x00\x00" + struct.pack("<I", 3) + b"hi\x00"))
    return msgs


@pytest.mark.parametrize("storage", STORAGES)
@pytest.mark.parametrize("big_endian_cdr", [False, True])
def test_every_storage_decodes_every_point_exactly(tmp_path, storage, big_endian_cdr):
    cs = clouds(4)
    bag = write_bag(tmp_path, storage, cloud_messages(cs, big_endian_cdr))
    points, report = slipnav.read_cloud(bag, topic="/points", return_report=True)
    np.testing.assert_array_equal(points, np.concatenate(cs))
    assert report["format"] == ("mcap" if storage.startswith("mcap") else "sqlite3")
    assert report["messages"] == 4 and report["messages_in_topic"] == 4
    assert report["used_index"] == (storage != "mcap-scanned")
    first, report = slipnav.read_cloud(bag, topic="/points", max_messages=2, return_report=True)
    np.testing.assert_array_equal(first, np.concatenate(cs[:2]))
    assert report["messages"] == 2 and report["messages_in_topic"] == 4
    with pytest.raises(slipnav.DataError, match=r"topic '/chatter' carries std_msgs/msg/String \(cdr\)"):
        slipnav.read_cloud(bag, topic="/chatter")
    with pytest.raises(slipnav.DataError, match=r"a bag needs a topic .* /points \(4 messages\)"):
        slipnav.read_cloud(bag)


@pytest.mark.parametrize("storage", STORAGES)
def test_a_window_of_recording_time_picks_its_messages(tmp_path, storage, cli):
    cs = clouds(4)  # recorded at 1, 2, 3 and 4 s: 0, 1, 2 and 3 s after the first
    bag = write_bag(tmp_path, storage, cloud_messages(cs))
    points, report = slipnav.read_cloud(bag, topic="/points", start_s=1.0, end_s=2.0, return_report=True)
    np.testing.assert_array_equal(points, np.concatenate(cs[1:3]))
    assert report["messages"] == 2 and report["messages_in_topic"] == 2
    np.testing.assert_array_equal(slipnav.read_cloud(bag, topic="/points", start_s=2.5), cs[3])
    with pytest.raises(slipnav.DataError, match=r"no messages on topic '/points' from 3.5 s to inf s \(--start, --end\): "
                                                r"the recording spans 3.000 s"):
        slipnav.read_cloud(bag, topic="/points", start_s=3.5)
    with pytest.raises(ValueError, match=r"a bag's window needs 0 <= start < end \(--start 2, --end 1\)"):
        slipnav.read_cloud(bag, topic="/points", start_s=2.0, end_s=1.0)
    done = run([cli, "segment", bag, "--topic", "/points", "--start", "0.5", "--end", "2.5", "-o",
                str(tmp_path / "m.json")])
    assert "2 of the 2 messages on '/points'" in done.stderr


def test_the_index_skips_chunks_of_other_topics(tmp_path):
    """Only the chunks holding the topic are decompressed where the summary indexes them: a chatter
    chunk that does not decompress is never touched, while a scan of every record stops at it."""
    cs = clouds(2)
    indexed = write_indexed_mcap(tmp_path / "indexed.mcap", cloud_messages(cs), corrupt_topic="/chatter")
    points, report = slipnav.read_cloud(indexed, topic="/points", return_report=True)
    np.testing.assert_array_equal(points, np.concatenate(cs))
    assert report["used_index"]
    scanned = write_indexed_mcap(tmp_path / "scanned.mcap", cloud_messages(cs), summary=False, corrupt_topic="/chatter")
    with pytest.raises(slipnav.DataError, match=r"scanned.mcap: corrupt MCAP chunk: a zstd chunk does not decompress"):
        slipnav.read_cloud(scanned, topic="/points")


def quaternion_z(yaw):
    return np.array([0.0, 0.0, np.sin(yaw / 2), np.cos(yaw / 2)])  # x y z w


def rotation_z(yaw):
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def tf_message(transforms, big_endian_cdr=False):
    """tf2_msgs/msg/TFMessage: (stamp [s], parent, child, translation, quaternion x y z w) each."""
    c = CdrWriter(big_endian_cdr)
    c.u32(len(transforms))
    for stamp, parent, child, t, q in transforms:
        sec = int(np.floor(stamp))
        c.u32(sec, "i")
        c.u32(int(round((stamp - sec) * 1e9)))
        c.string(parent)
        c.string(child)
        for v in list(t) + list(q):
            c.f64(v)
    return c.done()


def base_pose(t):
    """The robot in odom at time t [s]: driving along a line while turning at a constant rate, so
    that tf2's interpolation (lerp of the translation, slerp of the rotation) is exact."""
    return np.array([0.8 * t, 0.3 * t, 0.05 * t]), 0.2 * t


SENSOR_IN_BASE = (np.array([0.2, 0.0, 0.5]), 0.3)  # the sensor on the robot, on /tf_static


@pytest.mark.parametrize("storage", ["mcap-indexed", "mcap-scanned", "sqlite3"])
def test_a_moving_sensor_is_brought_into_the_fixed_frame(tmp_path, storage):
    """World points seen from a moving sensor: each cloud stamped between two /tf samples of the
    robot's pose and in the sensor's frame. Through the bag's TF every point returns to where it is
    in odom (float precision); read as recorded, the clouds do not line up."""
    rng = np.random.default_rng(3)
    stamps = [1.0, 2.0, 3.0]
    world = [rng.uniform(-4, 4, size=(150, 3)) for _ in stamps]
    msgs = [("/tf_static", "tf2_msgs/msg/TFMessage", 10**9 // 2,
             tf_message([(0.5, "base_link", "lidar", SENSOR_IN_BASE[0], quaternion_z(SENSOR_IN_BASE[1]))]))]
    for k, (stamp, pts) in enumerate(zip(stamps, world)):
        for t in (stamp - 0.3, stamp + 0.2):  # the robot's pose before and after the scan
            p, yaw = base_pose(t)
            msgs.append(("/tf", "tf2_msgs/msg/TFMessage", int(t * 1e9) + 1,
                         tf_message([(t, "/odom", "base_link", p, quaternion_z(yaw))], big_endian_cdr=k == 1)))
        p, yaw = base_pose(stamp)
        R_odom_lidar = rotation_z(yaw) @ rotation_z(SENSOR_IN_BASE[1])
        t_odom_lidar = p + rotation_z(yaw) @ SENSOR_IN_BASE[0]
        in_lidar = (pts - t_odom_lidar) @ R_odom_lidar  # R^T (p - t), row by row
        msgs.append(("/points", POINTCLOUD2, int(stamp * 1e9) + 5 * 10**6,
                     pointcloud2(in_lidar.astype(np.float32), stamp, frame="lidar")))
    # a cloud stamped after the last transform: no pose for it, skipped and counted
    msgs.append(("/points", POINTCLOUD2, 4 * 10**9, pointcloud2(world[0].astype(np.float32), 4.0, frame="lidar")))
    msgs.sort(key=lambda m: m[2])
    bag = write_bag(tmp_path, storage, msgs)
    points, report = slipnav.read_cloud(bag, topic="/points", return_report=True)
    assert report["fixed_frame"] == "odom" and report["skipped_no_transform"] == 1 and report["messages"] == 4
    np.testing.assert_allclose(points, np.concatenate(world), atol=2e-6 * 8)
    # A single scan's rays start at its sensor: the last cloud placed (stamp 3.0) says where it was.
    np.testing.assert_allclose(report["sensor_m"], t_odom_lidar, atol=1e-6)
    as_recorded = slipnav.read_cloud(bag, topic="/points", use_tf=False)
    assert len(as_recorded) == 4 * 150
    assert np.abs(as_recorded[:450] - np.concatenate(world)).max() > 1.0
    in_base, report = slipnav.read_cloud(bag, topic="/points", fixed_frame="base_link", return_report=True)
    assert report["fixed_frame"] == "base_link" and report["skipped_no_transform"] == 0  # static: always there
    p, yaw = base_pose(stamps[0])
    np.testing.assert_allclose(in_base[:150], (world[0] - p) @ rotation_z(yaw), atol=2e-6 * 8)  # R^T (p - t)
