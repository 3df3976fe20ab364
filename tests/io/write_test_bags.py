#!/usr/bin/python3
"""Writes the test bags of tests/io/bag_test.cpp and tests/cli/contract_test.cpp into OUTDIR.

ROS 1 bags with Debian's rosbag (the real writer), ROS 2 .db3 with sqlite3 and a CDR serialiser
written here from the format description (independent of latent's reader), the expected values
as CSV with %.17g and integer nanosecond stamps, and corrupt variants of the ROS 1 bag.

Usage: /usr/bin/python3 write_test_bags.py OUTDIR SEED N
"""
import os
import random
import sqlite3
import struct
import sys

try:
    import genpy
    import rosbag
    from geometry_msgs.msg import Vector3Stamped
    from sensor_msgs.msg import Imu, MagneticField
    from std_msgs.msg import Float64, String
except ImportError as e:  # the C++ test turns this into a failure with the same hint
    sys.stderr.write(f"write_test_bags.py: cannot import the ROS 1 writer ({e}); run scripts/setup.sh\n")
    sys.exit(3)

out, seed, n = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
rng = random.Random(seed)
T0 = 1_700_000_000 * 10**9 + 123_456_789  # absolute first stamp [ns]


def stamps(count, dt_ns):
    """Jittered integer stamps (±20 µs at 5 ms), strictly increasing."""
    return [T0 + i * dt_ns + rng.randrange(-20_000, 20_000) for i in range(count)]


def gauss():
    return rng.gauss(0.0, 1.0) * 10 ** rng.randrange(-6, 3)


imu = [(t, [gauss() for _ in range(6)]) for t in stamps(n, 5_000_000)]
mag = [(t, [gauss() * 1e-5 for _ in range(3)]) for t in stamps(n // 2, 10_000_000)]
v3 = [(t, [gauss() for _ in range(3)]) for t in stamps(40, 50_000_000)]
f64 = [(t, [gauss()]) for t in stamps(30, 100_000_000)]  # t = record (receive) time


def write_expected(name, rows):
    with open(os.path.join(out, name), "w") as f:
        for t, v in rows:
            f.write(str(t) + "," + ",".join("%.17g" % x for x in v) + "\n")


write_expected("imu_expected.csv", imu)
write_expected("mag_expected.csv", mag)
write_expected("v3_expected.csv", v3)
write_expected("f64_expected.csv", f64)


def gtime(ns):
    return genpy.Time(ns // 10**9, ns % 10**9)


def ros1(path, compression, chunk_threshold=8 * 1024, two_imu=False):
    with rosbag.Bag(path, "w", compression=compression, chunk_threshold=chunk_threshold) as bag:
        events = []
        for t, v in imu:
            m = Imu()
            m.header.stamp = gtime(t)
            m.header.frame_id = "imu_link"
            m.orientation.w = 1.0
            m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z = v[:3]
            m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z = v[3:]
            m.angular_velocity_covariance[0] = 1e-6
            events.append((t + 300_000, "/imu", m))
            if two_imu:
                events.append((t + 300_000, "/imu2", m))
        for t, v in mag:
            m = MagneticField()
            m.header.stamp = gtime(t)
            m.header.frame_id = "mag"
            m.magnetic_field.x, m.magnetic_field.y, m.magnetic_field.z = v
            events.append((t + 100_000, "/mag", m))
        for t, v in v3:
            m = Vector3Stamped()
            m.header.stamp = gtime(t)
            m.vector.x, m.vector.y, m.vector.z = v
            events.append((t + 1, "/v3", m))
        for t, v in f64:
            events.append((t, "/f64", Float64(data=v[0])))
        for k in range(3):
            events.append((T0 + k, "/note", String(data="static %d" % k)))
        events.sort(key=lambda e: e[0])
        for t, topic, m in events:
            bag.write(topic, m, t=gtime(t))


for comp in ("none", "bz2", "lz4"):
    ros1(os.path.join(out, f"imu_{comp}.bag"), comp)
imu_full, imu = imu, imu[:50]
ros1(os.path.join(out, "two_imu.bag"), "none", two_imu=True)
imu = imu_full

# Corrupt variants of imu_none.bag, patched at the fields they name.
good = open(os.path.join(out, "imu_none.bag"), "rb").read()


def save(name, data):
    open(os.path.join(out, name), "wb").write(data)


def u64_at(data, key, start=0, value=0):
    p = data.index(key, start) + len(key)
    return data[:p] + struct.pack("<Q", value) + data[p + 8:]


chunk = good.index(b"op=\x05")
index_pos = struct.unpack("<Q", good[good.index(b"index_pos=") + 10:][:8])[0]
save("wrong_op.bag", good[:chunk] + b"op=\x09" + good[chunk + 4:])
save("chunk_past_end.bag", u64_at(good, b"chunk_pos=", index_pos, len(good) + 1000))
save("index_past_end.bag", u64_at(good, b"index_pos=", 0, len(good) + 1000))
p = good.index(b"size=") + 5
save("bad_size.bag", good[:p] + struct.pack("<I", struct.unpack("<I", good[p:p + 4])[0] + 1) + good[p + 4:])
lz = open(os.path.join(out, "imu_lz4.bag"), "rb").read()
p = lz.index(b"size=") + 5
save("bad_size_lz4.bag", lz[:p] + struct.pack("<I", struct.unpack("<I", lz[p:p + 4])[0] - 7) + lz[p + 4:])
save("truncated_chunk.bag", u64_at(good, b"index_pos=", 0, 0)[:chunk + 3000])
save("md5.bag", good.replace(Imu._md5sum.encode(), b"0123456789abcdef0123456789abcdef"))
save("v12.bag", b"#ROSBAG V1.2\n" + bytes(64))
save("x.mcap", b"\x89MCAP0\r\n" + bytes(64))

# ROS 2: rosbag2's sqlite3 schema and CDR (encapsulation header, then fields aligned to their size
# relative to the end of that header).


class Cdr:
    def __init__(self, little=True):
        self.e = "<" if little else ">"
        self.head = b"\x00\x01\x00\x00" if little else b"\x00\x00\x00\x00"
        self.body = bytearray()

    def put(self, f, *v):
        size = struct.calcsize(f)
        while len(self.body) % size:
            self.body.append(0)
        self.body += struct.pack(self.e + f, *v)

    def header(self, t, frame):
        self.put("i", t // 10**9)
        self.put("I", t % 10**9)
        s = frame.encode() + b"\x00"
        self.put("I", len(s))
        self.body += s

    def doubles(self, v):
        for x in v:
            self.put("d", x)

    def bytes(self):
        return self.head + bytes(self.body)


def cdr_imu(t, v, little=True):
    c = Cdr(little)
    c.header(t, "imu_link")
    c.doubles([0, 0, 0, 1] + [0] * 9 + v[:3] + [0] * 9 + v[3:] + [0] * 9)
    return c.bytes()


def cdr_mag(t, v):
    c = Cdr()
    c.header(t, "mag")
    c.doubles(v + [0] * 9)
    return c.bytes()


def cdr_v3(t, v):
    c = Cdr()
    c.header(t, "")
    c.doubles(v)
    return c.bytes()


def cdr_f64(_, v):
    c = Cdr()
    c.doubles(v)
    return c.bytes()


def db3(path, topics, tables=("topics", "messages")):
    """topics: list of (name, type, [(receive_ns, blob)])."""
    if os.path.exists(path):
        os.remove(path)
    db = sqlite3.connect(path)
    if "topics" in tables:
        db.execute("CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
                   " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL)")
    if "messages" in tables:
        db.execute("CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,"
                   " timestamp INTEGER NOT NULL, data BLOB NOT NULL)")
    for k, (name, typ, msgs) in enumerate(topics, 1):
        db.execute("INSERT INTO topics VALUES (?, ?, ?, 'cdr', '')", (k, name, typ))
        if "messages" in tables:
            db.executemany("INSERT INTO messages(topic_id, timestamp, data) VALUES (?, ?, ?)",
                           [(k, t, b) for t, b in msgs])
    db.commit()
    db.close()


def ros2_topics(rows_imu):
    return [("/imu", "sensor_msgs/msg/Imu", [(t + 300_000, cdr_imu(t, v)) for t, v in rows_imu]),
            ("/imu_be", "sensor_msgs/msg/Imu", [(t + 300_000, cdr_imu(t, v, False)) for t, v in rows_imu[:20]]),
            ("/mag", "sensor_msgs/msg/MagneticField", [(t, cdr_mag(t, v)) for t, v in mag]),
            ("/v3", "geometry_msgs/msg/Vector3Stamped", [(t, cdr_v3(t, v)) for t, v in v3]),
            ("/f64", "std_msgs/msg/Float64", [(t, cdr_f64(t, v)) for t, v in f64]),
            ("/empty", "sensor_msgs/msg/Temperature", [])]


db3(os.path.join(out, "imu.db3"), ros2_topics(imu)[:1] + ros2_topics(imu)[2:])
db3(os.path.join(out, "two_imu.db3"), ros2_topics(imu[:30]))
db3(os.path.join(out, "empty_topic.db3"),
    [("/imu", "sensor_msgs/msg/Imu", [(T0, cdr_imu(T0, [0.0] * 6))]),
     ("/quiet", "sensor_msgs/msg/Imu", [])])
db3(os.path.join(out, "nomessages.db3"), [("/imu", "sensor_msgs/msg/Imu", [])], tables=("topics",))
db3(os.path.join(out, "short_blob.db3"),
    [("/imu", "sensor_msgs/msg/Imu", [(T0, cdr_imu(T0, [0.0] * 6)), (T0 + 5_000_000, cdr_imu(T0, [0.0] * 6)[:100])])])

# The directory `ros2 bag record` writes: metadata.yaml and the .db3 files, split in two.
half = len(imu) // 2


def bag_dir(name, storage="sqlite3", compression=""):
    d = os.path.join(out, name)
    os.makedirs(d, exist_ok=True)
    files = [f"{name}_0.db3", f"{name}_1.db3"]
    db3(os.path.join(d, files[0]), ros2_topics(imu[:half])[:1])
    db3(os.path.join(d, files[1]), ros2_topics(imu[half:])[:1])
    with open(os.path.join(d, "metadata.yaml"), "w") as f:
        f.write("rosbag2_bagfile_information:\n  version: 5\n"
                f"  storage_identifier: {storage}\n"
                f"  relative_file_paths:\n    - {files[0]}\n    - {files[1]}\n"
                f"  compression_format: \"{compression}\"\n"
                f"  compression_mode: \"{'FILE' if compression else ''}\"\n")


bag_dir("bagdir")
bag_dir("mcapdir", storage="mcap")
bag_dir("zstddir", compression="zstd")
