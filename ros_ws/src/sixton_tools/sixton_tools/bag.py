"""rosbag2-layout MCAP bags: a directory with ``metadata.yaml`` and ``<name>_0.mcap``
(``ros2msg`` schemas, CDR messages, chunked), written with the ``mcap`` library and readable by
``ros2 bag``, ``rosbags`` and Rerun. No ROS import here: the recorder node feeds it bytes.

Crash safety: every finished chunk goes straight to the file (no user-space buffer), so a
recorder killed mid-run leaves everything up to its last chunk; ``read_bag(..., recover=True)``
(or ``rerun mcap --recover``) gets it back. ``metadata.yaml`` is rewritten atomically once a second
and at the end.
"""
from __future__ import annotations

import os
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import yaml
from mcap.reader import make_reader
from mcap.records import Channel, Chunk, Message, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, Writer

from .msgdefs import full_definition, ros_type_name

# A flipped bit is an error, not data: both readers check every CRC (tests/test_faults.py turns
# this off to show that its comparison with the original would see the wrong data then).
VALIDATE_CRCS = True
# One chunk bounds what a killed recorder loses: 64 KiB is about half a second of a full run.
CHUNK_BYTES = 64 * 1024


class BagError(RuntimeError):
    """A bag cannot be written or read (the message says why and where)."""


class _UnbufferedFile:
    """File object for mcap.Writer that hands every write to the OS at once."""

    def __init__(self, path: Path):
        self._fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        self._pos = 0

    def write(self, data) -> int:
        view = memoryview(data)
        while view:
            written = os.write(self._fd, view)
            view = view[written:]
        self._pos += len(data)
        return len(data)

    def tell(self) -> int:
        return self._pos

    def flush(self) -> None:
        pass

    def close(self) -> None:
        os.close(self._fd)


@dataclass
class _Topic:
    channel_id: int
    type_name: str          # pkg/msg/Name
    qos: str                # rosbag2's offered_qos_profiles YAML text
    count: int = 0


class BagWriter:
    """Write raw CDR messages of ROS topics into a rosbag2 MCAP directory."""

    def __init__(self, directory: str | Path, chunk_bytes: int = CHUNK_BYTES):
        self.directory = Path(directory)
        if self.directory.exists() and any(self.directory.iterdir()):
            raise BagError(f"bag directory {self.directory} exists and is not empty")
        self.directory.mkdir(parents=True, exist_ok=True)
        self.file_name = f"{self.directory.name}_0.mcap"
        self._file = _UnbufferedFile(self.directory / self.file_name)
        self._writer = Writer(self._file, chunk_size=chunk_bytes, compression=CompressionType.NONE)
        self._writer.start(profile="ros2", library="sixton_tools")
        self._topics: dict[str, _Topic] = {}
        self._schemas: dict[str, int] = {}
        self._first_ns = None
        self._last_ns = None
        self._last_metadata = 0.0
        self._closed = False
        self._write_metadata()

    def add_topic(self, topic: str, type_name: str, qos_yaml: str = "") -> None:
        """Declare a topic before its first message; ``type_name`` as pkg/msg/Name or pkg/Name."""
        ros_name = ros_type_name(type_name)
        if ros_name not in self._schemas:
            self._schemas[ros_name] = self._writer.register_schema(
                name=ros_name, encoding="ros2msg", data=full_definition(ros_name).encode())
        channel = self._writer.register_channel(topic=topic, message_encoding="cdr",
                                                schema_id=self._schemas[ros_name],
                                                metadata={"offered_qos_profiles": qos_yaml})
        self._topics[topic] = _Topic(channel, ros_name, qos_yaml)

    def write(self, topic: str, cdr: bytes, log_time_ns: int, publish_time_ns: int | None = None) -> None:
        entry = self._topics[topic]
        self._writer.add_message(channel_id=entry.channel_id, log_time=log_time_ns, data=cdr,
                                 publish_time=log_time_ns if publish_time_ns is None else publish_time_ns,
                                 sequence=entry.count)
        entry.count += 1
        self._first_ns = log_time_ns if self._first_ns is None else min(self._first_ns, log_time_ns)
        self._last_ns = log_time_ns if self._last_ns is None else max(self._last_ns, log_time_ns)
        now = time.monotonic()
        if now - self._last_metadata > 1.0:
            self._write_metadata()

    @property
    def message_count(self) -> int:
        return sum(t.count for t in self._topics.values())

    def close(self) -> None:
        if self._closed:
            return
        self._writer.finish()
        self._file.close()
        self._closed = True
        self._write_metadata()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _write_metadata(self) -> None:
        self._last_metadata = time.monotonic()
        start = self._first_ns or 0
        duration = (self._last_ns - self._first_ns) if self._first_ns is not None else 0
        info = {
            "version": 9,
            "storage_identifier": "mcap",
            "duration": {"nanoseconds": duration},
            "starting_time": {"nanoseconds_since_epoch": start},
            "message_count": self.message_count,
            "topics_with_message_count": [
                {"topic_metadata": {"name": name, "type": t.type_name, "serialization_format": "cdr",
                                    "offered_qos_profiles": t.qos, "type_description_hash": ""},
                 "message_count": t.count}
                for name, t in self._topics.items()],
            "compression_format": "",
            "compression_mode": "",
            "relative_file_paths": [self.file_name],
            "files": [{"path": self.file_name, "starting_time": {"nanoseconds_since_epoch": start},
                       "duration": {"nanoseconds": duration},
                       "message_count": self.message_count}],
            "custom_data": {},
            "ros_distro": "jazzy",
        }
        tmp = self.directory / "metadata.yaml.tmp"
        tmp.write_text(yaml.safe_dump({"rosbag2_bagfile_information": info}, sort_keys=False))
        os.replace(tmp, self.directory / "metadata.yaml")


@dataclass
class BagMessage:
    topic: str
    type_name: str       # pkg/msg/Name
    schema_text: str
    log_time_ns: int
    data: bytes          # CDR


def mcap_path(bag: str | Path) -> Path:
    """The .mcap file of a bag directory (or the path itself if it is an .mcap file)."""
    bag = Path(bag)
    if bag.is_file():
        return bag
    if not bag.is_dir():
        raise BagError(f"no bag at {bag}")
    files = sorted(bag.glob("*.mcap"))
    if not files:
        raise BagError(f"bag directory {bag} holds no .mcap file")
    return files[0]


def read_bag(bag: str | Path, topics: set[str] | None = None, recover: bool = False) -> Iterator[BagMessage]:
    """Messages of a bag in file order. A complete file is read through its index; with
    ``recover=True`` a file without summary (a killed recorder) is streamed chunk by chunk and
    whatever follows the last complete record is dropped. Corrupt files raise BagError."""
    path = mcap_path(bag)
    try:
        with open(path, "rb") as f:
            try:
                reader = make_reader(f, validate_crcs=VALIDATE_CRCS)
                messages = (BagMessage(channel.topic, schema.name, schema.data.decode(), message.log_time,
                                       message.data)
                            for schema, channel, message in
                            reader.iter_messages(topics=list(topics) if topics else None))
                if recover:
                    # all or nothing: a file that fails halfway is read again from its start by the
                    # recovery below, and what was already yielded would come twice (found by
                    # tests/test_faults.py comparing every read with the original)
                    messages = list(messages)
                yield from messages
                return
            except BagError:
                raise
            except Exception as exc:
                if not recover:
                    raise BagError(f"{path}: not a complete MCAP file ({exc}); "
                                   "a killed recorder leaves one: read it with recover=True") from None
        yield from _recover(path, topics)
    except OSError as exc:
        raise BagError(f"cannot read {path}: {exc.strerror}") from None


def _recover(path: Path, topics: set[str] | None) -> Iterator[BagMessage]:
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    try:
        with open(path, "rb") as f:
            stream = StreamReader(f, skip_magic=False, emit_chunks=False, validate_crcs=VALIDATE_CRCS,
                                  record_size_limit=1 << 28)  # a corrupt length must not allocate GBs
            for record in _complete_records(stream):
                if isinstance(record, Schema):
                    schemas[record.id] = record
                elif isinstance(record, Channel):
                    channels[record.id] = record
                elif isinstance(record, Message):
                    channel = channels.get(record.channel_id)
                    if channel is None:
                        raise BagError(f"{path}: message on unknown channel {record.channel_id}")
                    if topics and channel.topic not in topics:
                        continue
                    schema = schemas.get(channel.schema_id)
                    if schema is None:
                        raise BagError(f"{path}: channel {channel.topic} names an unknown schema")
                    yield BagMessage(channel.topic, schema.name, schema.data.decode(), record.log_time, record.data)
                elif isinstance(record, Chunk):
                    continue
    except OSError as exc:
        raise BagError(f"cannot read {path}: {exc.strerror}") from None


def _complete_records(stream: StreamReader):
    """Records until the first incomplete or corrupt one (which ends a killed recording)."""
    records = stream.records
    first = True
    while True:
        try:
            record = next(records)
        except StopIteration:
            return
        except Exception as exc:
            if first:
                raise BagError(f"not an MCAP file ({type(exc).__name__}: {exc})") from None
            return  # the torn end of a killed recording, or corruption: keep what came before
        first = False
        yield record
