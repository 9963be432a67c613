#!/usr/bin/env python3
"""Reads a tvdsim MCAP file with the MCAP project's own Python reader (`mcap`) and protobuf
decoder (`mcap-protobuf-support`, on Google's `protobuf`), independent of the Rust writer, and
prints what tests/mcap.rs checks as one JSON object on stdout:

- "channels": every channel's topic, schema name, schema encoding and message encoding;
- "statistics": the summary's message count, start and end time (ns) and per-channel counts;
- "counted": messages counted by reading the data section (each one decoded);
- "poses": world -> chassis from /tf, one [log_time_ns, tx, ty, tz, qx, qy, qz, qw] per message;
- "wheel_frames": the child frames of the first /tf message, with their parents;
- "plots": every plot topic's messages, each a {field: value} map (enums by their names);
- "scene_entities": the ids of the entities on /scene, and the primitives the first update held;
- "metadata": every metadata record, {name: {key: value}}.

Usage: mcap_read.py FILE.mcap
"""

import json
import sys

from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory


def scalar_fields(msg):
    out = {}
    for field in msg.DESCRIPTOR.fields:
        value = getattr(msg, field.name)
        if field.enum_type is not None:
            value = field.enum_type.values_by_number[value].name
        out[field.name] = value
    return out


def main(path):
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        stats = summary.statistics
        channels = []
        for cid in sorted(summary.channels):
            ch = summary.channels[cid]
            schema = summary.schemas.get(ch.schema_id)
            channels.append(
                {
                    "topic": ch.topic,
                    "message_encoding": ch.message_encoding,
                    "schema": schema.name if schema else None,
                    "schema_encoding": schema.encoding if schema else None,
                }
            )
        out = {
            "channels": channels,
            "statistics": {
                "message_count": stats.message_count,
                "start_ns": stats.message_start_time,
                "end_ns": stats.message_end_time,
                "channel_message_counts": {
                    summary.channels[c].topic: n
                    for c, n in stats.channel_message_counts.items()
                },
            },
            "counted": 0,
            "poses": [],
            "wheel_frames": [],
            "plots": {},
            "scene_entities": [],
            "scene_first_update": {},
            "metadata": {},
        }
        entity_ids = set()
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            out["counted"] += 1
            topic = channel.topic
            if topic == "/tf":
                for tf in decoded.transforms:
                    if tf.parent_frame_id == "world" and tf.child_frame_id == "chassis":
                        t, r = tf.translation, tf.rotation
                        out["poses"].append(
                            [message.log_time, t.x, t.y, t.z, r.x, r.y, r.z, r.w]
                        )
                if not out["wheel_frames"]:
                    out["wheel_frames"] = [
                        [tf.parent_frame_id, tf.child_frame_id] for tf in decoded.transforms
                    ]
            elif topic == "/scene":
                for e in decoded.entities:
                    entity_ids.add(e.id)
                # The update with the pad (the static entities, written once at the first sample).
                if not out["scene_first_update"] and any(e.id == "pad" for e in decoded.entities):
                    out["scene_first_update"] = {
                        e.id: {
                            "frame": e.frame_id,
                            "cubes": len(e.cubes),
                            "cylinders": len(e.cylinders),
                            "arrows": len(e.arrows),
                            "lines": len(e.lines),
                        }
                        for e in decoded.entities
                    }
            else:
                out["plots"].setdefault(topic, []).append(scalar_fields(decoded))
        out["scene_entities"] = sorted(entity_ids)
        for record in reader.iter_metadata():
            out["metadata"][record.name] = dict(record.metadata)
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main(sys.argv[1])
