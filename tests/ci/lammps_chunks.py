"""The velocity profiles of both codes, shared by the LAMMPS comparison scripts:
the blocks of a LAMMPS `fix ave/chunk` file (the exported scene's profiles.txt) and
the `/profiles` messages of an sdpd trace."""

import json

from mcap.reader import make_reader


def read_chunks(path, *columns):
    """[(step, {column: [values per chunk]})] for the named columns of each block."""
    out, cols = [], None
    lines = iter(open(path).read().splitlines())
    for line in lines:
        t = line.strip()
        if not t:
            continue
        if t.startswith("#"):
            w = t[1:].split()
            if w and w[0] == "Chunk":
                cols = w
            continue
        step, n, _ = (int(x) for x in t.split())
        block = {c: [] for c in columns}
        for _ in range(n):
            f = next(lines).split()
            for c in columns:
                block[c].append(float(f[cols.index(c)]))
        out.append((step, block))
    return out


def sdpd_profiles(path):
    """[(step, slab centres, mean v_x)] of the `/profiles` messages of an sdpd trace."""
    out = []
    with open(path, "rb") as f:
        for _, _, message in make_reader(f).iter_messages(topics=["/profiles"]):
            doc = json.loads(message.data)
            out.append((doc["step"], doc["y"], doc["vx"]))
    return out
