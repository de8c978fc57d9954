#!/usr/bin/env python3
# reads a bag with rosbag's python api (debian's python3-rosbag: the reader rqt_bag uses) and
# prints json: per topic its type, message count, and what deserialising every message gave
# (std_msgs/String: the first text; sensor_msgs/JointState: names and positions count;
# sensor_msgs/Image: width, height, encoding, bytes). exits 1 with a message when it cannot.
import json
import sys

import rosbag


def main(path):
    out = {"topics": {}, "messages": 0}
    with rosbag.Bag(path) as bag:
        info = bag.get_type_and_topic_info()
        for topic, t in info.topics.items():
            out["topics"][topic] = {"type": t.msg_type, "count": t.message_count, "read": 0}
        out["compression"] = bag.get_compression_info().compression
        for topic, msg, stamp in bag.read_messages():
            entry = out["topics"][topic]
            entry["read"] += 1
            out["messages"] += 1
            kind = msg._type
            if kind == "std_msgs/String":
                json.loads(msg.data)  # every text is json
                entry.setdefault("first", msg.data[:200])
            elif kind == "sensor_msgs/JointState":
                entry["names"] = len(msg.name)
                entry["positions"] = len(msg.position)
                entry["last_position"] = list(msg.position)
            elif kind == "sensor_msgs/Image":
                entry["width"], entry["height"], entry["encoding"] = msg.width, msg.height, msg.encoding
                entry["bytes"] = len(msg.data)
                entry["step"] = msg.step
    print(json.dumps(out))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: read_bag.py FILE.bag")
    try:
        main(sys.argv[1])
    except Exception as e:  # the message names the file
        sys.exit(f"read_bag.py: {sys.argv[1]}: {type(e).__name__}: {e}")
