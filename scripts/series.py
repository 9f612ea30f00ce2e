"""What the plot and analysis scripts share: the CSV series sphfsi writes
(probes.csv, diagnostics.csv, loads/<body>.csv) and data/validation holds,
and the dimension of a run.

CSV: lines starting with # are comments, the first row names the columns,
the first column is time. Every reader stops with a message naming the
file when it is missing, empty or lacks the column asked for.
"""
import base64
import csv
import glob
import math
import os
import re
import struct
import zlib


def _rows(path):
    """(header, data rows) of a CSV file; exits with a message when the file
    is missing or holds no header."""
    if os.path.isdir(path):
        raise SystemExit(f"{path}: is a directory, not a CSV file")
    try:
        with open(path) as f:
            rows = [r for r in csv.reader(line for line in f if not line.startswith("#")) if r]
    except FileNotFoundError:
        raise SystemExit(f"{path}: no such file") from None
    except OSError as e:
        raise SystemExit(f"{path}: {e.strerror}") from None
    if not rows:
        raise SystemExit(f"{path}: empty (no header row)")
    return [c.strip() for c in rows[0]], rows[1:]


def read_header(path):
    """The column names of a CSV file, time first."""
    return _rows(path)[0]


def read_columns(path, cols=None):
    """(header, t, {column: values}) of the named columns (all but the first
    when None), sorted by t. A value that is not a number (nan, inf, empty)
    is read as nan or inf as float() reads it."""
    header, rows = _rows(path)
    cols = header[1:] if cols is None else list(cols)
    missing = [c for c in cols if c not in header]
    if missing:
        raise SystemExit(f"{path}: no column {', '.join(repr(c) for c in missing)} "
                         f"(it has {', '.join(header)})")
    if not rows:
        raise SystemExit(f"{path}: no rows yet, only the header")
    idx = [header.index(c) for c in cols]

    def num(s):
        try:
            return float(s)
        except ValueError:
            return math.nan

    try:
        data = sorted([float(r[0])] + [num(r[j]) for j in idx] for r in rows)
    except (ValueError, IndexError):
        raise SystemExit(f"{path}: a row is malformed (too few values, or a time that is "
                         "not a number)") from None
    t = [r[0] for r in data]
    return header, t, {c: [r[1 + k] for r in data] for k, c in enumerate(cols)}


def read_series(path, col=None, drop_nan=False):
    """(t, values) of column `col` (by name; the second column when None),
    sorted by t. With drop_nan, rows whose value is nan (a probe with no
    fluid in reach) are left out."""
    header = read_header(path)
    if col is None:
        if len(header) < 2:
            raise SystemExit(f"{path}: only one column ({header[0]})")
        col = header[1]
    _, t, v = read_columns(path, [col])
    pts = list(zip(t, v[col]))
    if drop_nan:
        pts = [p for p in pts if not math.isnan(p[1])]
    return [p[0] for p in pts], [p[1] for p in pts]


def require_run(run):
    """Exits with a message unless `run` is a directory."""
    if not os.path.isdir(run):
        raise SystemExit(f"{run}: no such run directory (the --output of sphfsi run)")


def frame_files(run):
    """The run's frames in time order: those its .pvd lists, else frames/*.vtp."""
    for pvd in sorted(glob.glob(os.path.join(run, "*.pvd"))):
        try:
            text = open(pvd).read()
        except OSError:
            continue
        entries = re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', text)
        files = [os.path.join(run, f) for _, f in sorted(entries, key=lambda e: float(e[0]))]
        if files:
            return files
    return sorted(glob.glob(os.path.join(run, "frames", "*.vtp")))


_TYPES = {"Float64": "d", "Float32": "f", "Int64": "q", "Int32": "i", "UInt8": "B"}


def read_array(path, name):
    """The values (a flat tuple) of the array called name (a point array,
    the Points or the TimeValue field) of a frame that sphfsi wrote: VTK
    XML PolyData, appended data, base64, zlib compressed (UInt32 or UInt64
    block headers)."""
    raw = open(path, "rb").read()
    try:
        i = raw.index(b"<AppendedData")
        head = raw[:i].decode()
        data = raw[raw.index(b"_", i) + 1:]
    except (ValueError, UnicodeDecodeError):
        raise SystemExit(f"{path}: not a frame of sphfsi (no appended data)") from None
    if 'encoding="base64"' not in raw[i:i + 64].decode(errors="replace") \
            or "vtkZLibDataCompressor" not in head:
        raise SystemExit(f"{path}: unsupported VTP encoding (expected base64, zlib)")
    wide = 'header_type="UInt64"' in head
    m = re.search(r'<DataArray type="(\w+)" Name="%s"[^>]*?format="appended"[^>]*?offset="(\d+)"'
                  % re.escape(name), head)
    if not m:
        raise SystemExit(f"{path}: no {name} array")
    if m.group(1) not in _TYPES:
        raise SystemExit(f"{path}: array {name} has unsupported type {m.group(1)}")
    code = _TYPES[m.group(1)]
    fmt, word = ("<Q", 8) if wide else ("<I", 4)
    off = int(m.group(2))
    first = base64.b64decode(data[off:off + (3 * word + 2) // 3 * 4])
    nb = struct.unpack(fmt, first[:word])[0]
    hb = ((3 + nb) * word + 2) // 3 * 4  # the block header, base64 on its own
    sizes = struct.unpack("<%d%s" % (3 + nb, fmt[1]), base64.b64decode(data[off:off + hb]))[3:]
    comp = base64.b64decode(data[off + hb:off + hb + (sum(sizes) + 2) // 3 * 4])
    buf, p = b"", 0
    for c in sizes:
        buf += zlib.decompress(comp[p:p + c])
        p += c
    n = len(buf) // struct.calcsize(code)
    return struct.unpack("<%d%s" % (n, code), buf)


def read_points(path):
    """The particle positions (a flat list x0, y0, z0, x1, ...) of a frame."""
    return read_array(path, "Points")


def run_dimension(run):
    """2 or 3: a 2D run's frames have z = 0 for every particle. None when
    the run has no frame."""
    for path in frame_files(run):
        if os.path.isfile(path):
            xyz = read_points(path)
            return 2 if all(z == 0.0 for z in xyz[2::3]) else 3
    return None
