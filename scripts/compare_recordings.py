"""Compare the recordings of two folders, file by file: are their messages identical, and which
metadata records and schemas differ. A refactor that keeps behaviour keeps every message.

    .venv/bin/python scripts/compare_recordings.py BEFORE_DIR AFTER_DIR

Exit status 0 when every recording's messages are identical, 1 otherwise.
"""
import hashlib
import sys
from pathlib import Path

from mcap.reader import make_reader


def digest(path: Path):
    """(sha256 of every message's topic, log time and bytes in file order, metadata, schema digests)."""
    h, schemas = hashlib.sha256(), {}
    with open(path, "rb") as f:
        reader = make_reader(f)
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            h.update(channel.topic.encode())
            h.update(message.log_time.to_bytes(8, "little"))
            h.update(message.data)
            schemas[schema.name] = hashlib.sha256(schema.data).hexdigest()
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
    return h.hexdigest(), metadata, schemas


def main(before: str, after: str) -> int:
    """Print one line per recording of ``before``; 0 when every one's messages are identical."""
    same = True
    for path in sorted(Path(before).glob("*.mcap")):
        other = Path(after) / path.name
        if not other.is_file():
            print(f"{path.name}: missing in {after}")
            same = False
            continue
        (ma, meta_a, sch_a), (mb, meta_b, sch_b) = digest(path), digest(other)
        line = f"{path.name}: messages {'identical' if ma == mb else 'DIFFER'}"
        line += "".join(f"; metadata '{k}' differs" for k in sorted(set(meta_a) | set(meta_b))
                        if meta_a.get(k) != meta_b.get(k))
        line += "".join(f"; schema {k} differs" for k in sorted(set(sch_a) | set(sch_b))
                        if sch_a.get(k) != sch_b.get(k))
        print(line)
        same &= ma == mb
    return 0 if same else 1


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print("usage: compare_recordings.py BEFORE_DIR AFTER_DIR", file=sys.stderr)
        sys.exit(2)
    sys.exit(main(*sys.argv[1:]))
