#!/usr/bin/env python3
"""Hostile-input probe of every foldfree subcommand (issue 17).

Each case runs the `foldfree` binary in a fresh folder of its own on one bad input file, option value or output
path, and checks from outside the process what any user would see:

- refused cases: the exit status is 1 or 2 (not 0, not a signal, not a time-out), standard error names the culprit
  (file or option), and the folder afterwards holds exactly the files it held before, byte for byte (no output, no
  hidden temporary file, an existing output given without --force untouched);
- accepted cases (valid inputs, UTF-8 byte-order marks, CR or CRLF line ends): the exit status is 0 and every
  output is well formed;
- cases that may go either way: no signal, no time-out, and when the exit status is 0 the outputs are well formed
  (complete files, no NaN or infinity in them);
- every case: standard error shows no memory address, no 40-digit number, no internal (C++ or library) name, and a
  folder given as an input is not reported as a missing file.

The cases are generated: every input option of every subcommand gets the hostile contents of its file type, every
number option gets NaN, infinities, 1e309 and the out-of-range values, every output option gets the bad paths.
Every subcommand also gets baseline runs on valid files, so a refusal is a refusal of the hostile part only.

Usage: hostile_input_probe.py FOLDFREE_BINARY WORK_FOLDER [--only SUBSTRING]
Exit status: 0 when every case behaved, 1 otherwise (the failing cases are listed)."""
import gzip
import hashlib
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import threading
import time
import zlib
from concurrent.futures import ThreadPoolExecutor

# A case that takes longer than this is taken for a hang: the inputs are tiny (24^3 voxels, a few landmarks, meshes of
# a dozen triangles), so a valid run takes a fraction of a second.
TIMEOUT = 60
# Cases are independent (a folder each) and mostly process start-up, so two run per core: the probe stays within
# a few minutes on 2 cores, and a case that hangs until the time-out does not hold the others up.
WORKERS = min(8, 2 * (os.cpu_count() or 1))

# What a case expects. A tuple of strings means "refused, and standard error contains each of them".
ACCEPT = "accept"  # exit 0 and well-formed outputs
EITHER = "either"  # exit 0, 1 or 2; when 0, well-formed outputs

# Markers in a case's file table besides file contents.
FOLDER = "<folder>"  # an empty folder
READ_ONLY_FOLDER = "<read-only folder>"  # an empty folder nobody may write in
NONFINITE = ("nan", "inf", "-inf", "1e309")
HUGE_INTEGER = "99999999999999999999"  # more than 64 bits

ADDRESS = re.compile(r"\b0x[0-9a-fA-F]{6,}\b")
LONG_NUMBER = re.compile(r"\d{40,}")
# Names a user should never read: C++ namespaces, library classes, exception plumbing, crash reports.
INTERNAL = re.compile(
    r"\b(?:itk|vtk|std|foldfree|Eigen|openvdb|CLI|nlohmann|tetgen)::|\bvtk[A-Z][A-Za-z]+\b|\bitk[A-Z][A-Za-z]+\b"
    r"|terminate called|Assertion|what\(\)|ExceptionObject|basic_string|\bsto(?:i|l|ul|ull|d|f)\b|Location: "
    r"|\bFile: /|Segmentation fault|core dumped|Aborted|ITK ERROR|\.(?:h|hxx|cxx|cpp):\s*\d+"
    r"|\.foldfree-(?:partial|previous)-"  # the hidden temporary files: the message is to name the output
    # a function name: two or more capitalised words run together, then a colon or a parenthesis
    r"|\b[A-Z][a-z]+(?:[A-Z][a-z0-9]+)+(?=[:(])"
)


# ----------------------------------------------------------------------------------------------------------------
# File contents (bytes or text). Every image has 24^3 voxels, physical box [-12, 12]^3 mm in LPS.
# ----------------------------------------------------------------------------------------------------------------

SIZE = (24, 24, 24)
VOXELS = SIZE[0] * SIZE[1] * SIZE[2]


def ball():
    """Voxel values (x fastest) of a label map: 1 in a ball of radius 7 voxels in the middle of the grid, else 0."""
    values = []
    for z in range(SIZE[2]):
        for y in range(SIZE[1]):
            for x in range(SIZE[0]):
                values.append(1 if (x - 11.5) ** 2 + (y - 11.5) ** 2 + (z - 11.5) ** 2 < 49 else 0)
    return values


BALL = ball()
MIDDLE = (12 * SIZE[1] + 12) * SIZE[0] + 12  # a voxel inside the ball


def floats(values):
    return struct.pack("<%df" % len(values), *values)


def with_value(values, index, value):
    values = list(values)
    values[index] = value
    return values


def meta_image(data=None, element="MET_UCHAR", dims=None, spacing="1 1 1", matrix="1 0 0 0 1 0 0 0 1",
               offset="-12 -12 -12", ndims=3, channels=1, data_file="LOCAL", extra=""):
    """A MetaImage .mha; `dims` overrides the declared DimSize (a lying header), the other fields are text."""
    if data is None:
        data = bytes(BALL)
    header = (
        "ObjectType = Image\nNDims = %d\nBinaryData = True\nBinaryDataByteOrderMSB = False\n%s"
        "TransformMatrix = %s\nOffset = %s\nElementSpacing = %s\nDimSize = %s\n%sElementType = %s\n"
        "ElementDataFile = %s\n" % (ndims, extra, matrix, offset, spacing, " ".join(map(str, dims or SIZE)),
                                    "ElementNumberOfChannels = %d\n" % channels if channels > 1 else "", element,
                                    data_file)
    )
    return header.encode() + (data if data_file == "LOCAL" else b"")


def nifti(data=None, datatype=2, bitpix=8, vector=False, dims=None, pixdim=(1, 1, 1), vox_offset=352.0,
          sform=((-1, 0, 0, 12), (0, -1, 0, 12), (0, 0, 1, -12)), gz=False, qform=False):
    """A NIfTI-1 single file: uint8 scalars, or with `vector` 3-vectors (5-D, the layout ITK writes fields in).
    The grid is given by the sform, or with `qform` by the qform and pixdim (the same grid: a half turn about z)."""
    dims = dims or SIZE
    header = bytearray(352)
    struct.pack_into("<i", header, 0, 348)
    struct.pack_into("<8h", header, 40, 5 if vector else 3, dims[0], dims[1], dims[2], 1, 3 if vector else 1, 1, 1)
    struct.pack_into("<h", header, 68, 1007 if vector else 0)  # intent: vector
    struct.pack_into("<hh", header, 70, datatype, bitpix)
    struct.pack_into("<8f", header, 76, 1, pixdim[0], pixdim[1], pixdim[2], 1, 1, 1, 1)
    struct.pack_into("<f", header, 108, vox_offset)
    struct.pack_into("<f", header, 112, 1.0)  # scl_slope
    if qform:
        struct.pack_into("<hh", header, 252, 1, 0)  # qform scanner, no sform: the spacing is pixdim
        struct.pack_into("<6f", header, 256, 0, 0, 1, 12, 12, -12)  # quatern_b, c, d, qoffset_x, y, z
    else:
        struct.pack_into("<hh", header, 252, 0, 1)  # qform 0, sform scanner
        for row, values in enumerate(sform):
            struct.pack_into("<4f", header, 280 + 16 * row, *values)
    header[344:348] = b"n+1\0"
    if data is None:
        data = floats([0.0] * (3 * VOXELS)) if vector else bytes(BALL)
    blob = bytes(header) + data
    return gzip.compress(blob, mtime=0) if gz else blob


def nrrd(data=None, sizes="24 24 24", encoding="raw", directions="(1,0,0) (0,1,0) (0,0,1)", origin="(-12,-12,-12)"):
    header = ("NRRD0004\ntype: unsigned char\ndimension: 3\nspace: left-posterior-superior\nsizes: %s\n"
              "space directions: %s\nspace origin: %s\nencoding: %s\nendian: little\n\n"
              % (sizes, directions, origin, encoding))
    return header.encode() + (bytes(BALL) if data is None else data)


def smooth_field(scale=0.3):
    """A displacement field of small, smooth values (3 floats per voxel, x fastest)."""
    values = []
    for z in range(SIZE[2]):
        for y in range(SIZE[1]):
            for x in range(SIZE[0]):
                values += [scale * math.sin(y / 4.0), scale * math.cos(z / 5.0), scale * math.sin(x / 6.0)]
    return values


FIELD = smooth_field()


def png_chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png(width=64, height=64, depth=8, colour=0, rows=None, ihdr=None, interlace=0):
    """An 8-bit grey PNG with a smooth pattern; `ihdr` overrides the declared size (a lying header)."""
    channels = {0: 1, 2: 3, 4: 2, 6: 4, 3: 1}.get(colour, 1)
    if rows is None:
        line = lambda y: bytes((x * 3 + y * 2) % 256 for x in range(width * channels * max(1, depth // 8)))
        rows = b"".join(b"\0" + line(y) for y in range(height))
    declared = ihdr or (width, height)
    blob = b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", declared[0], declared[1], depth,
                                                                 colour, 0, 0, interlace))
    return blob + png_chunk(b"IDAT", zlib.compress(rows)) + png_chunk(b"IEND", b"")


def interlaced_rows(width=64, height=64):
    """The filtered rows of an 8-bit grey Adam7 image: its seven passes, each a smaller image of its own."""
    rows = b""
    for x0, y0, dx, dy in ((0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2),
                           (0, 1, 1, 2)):
        for y in range(y0, height, dy):
            rows += b"\0" + bytes((x * 3 + y * 2) % 256 for x in range(x0, width, dx))
    return rows


def mark(text, how):
    """The same text with a byte-order mark, CR-only or CRLF line ends: every text reader must accept them."""
    if how == "BOM":
        return b"\xef\xbb\xbf" + text.encode()
    return text.replace("\n", "\r" if how == "CR" else "\r\n").encode()


LINE_ENDS = ("BOM", "CR", "CRLF")

# Landmarks: the 4 corners of a tetrahedron hold, the centre moves 2 mm; all inside the 24^3 mm image box.
PAIRS_HEADER = "fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z\n"
CORNERS = "-9,-9,-9,-9,-9,-9\n9,9,-9,9,9,-9\n9,-9,9,9,-9,9\n-9,9,9,-9,9,9\n"
PAIRS = PAIRS_HEADER + CORNERS + "0,0,0,2,1,0\n"
FIXED_POINTS = [(-9, -9, -9), (9, 9, -9), (9, -9, 9), (-9, 9, 9), (0, 0, 0)]
MOVING_POINTS = FIXED_POINTS[:4] + [(2, 1, 0)]


def point_csv(points, labels=True):
    return "x,y,z%s\n" % (",label" if labels else "") + "".join(
        "%s,%s,%s%s\n" % (p + (",p%d" % (i + 1) if labels else "",)) for i, p in enumerate(points))


def fcsv(points, system="LPS", labels=None):
    labels = labels or ["p%d" % (i + 1) for i in range(len(points))]
    rows = "".join("vtkMRMLMarkupsFiducialNode_%d,%s,%s,%s,0,0,0,1,1,1,0,%s,,\n" % ((i,) + tuple(p) + (labels[i],))
                   for i, p in enumerate(points))
    return ("# Markups fiducial file version = 4.11\n# CoordinateSystem = %s\n"
            "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n" % system) + rows


def mrk_json(points, units="mm", status="defined", labels=None):
    labels = labels or ["p%d" % (i + 1) for i in range(len(points))]
    control = [{"id": str(i + 1), "label": labels[i], "position": list(p), "positionStatus": status}
               for i, p in enumerate(points)]
    return json.dumps({"@schema": "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/"
                                  "Resources/Schema/markups-schema-v1.0.3.json#",
                       "markups": [{"type": "Fiducial", "coordinateSystem": "LPS", "coordinateUnits": units,
                                    "controlPoints": control}]}, indent=1)


def pts(points, kind="point", count=None):
    return "%s\n%s\n" % (kind, len(points) if count is None else count) + "".join("%s %s %s\n" % p for p in points)


SINGLE_SET = {".csv": point_csv, ".txt": point_csv, ".fcsv": fcsv, ".mrk.json": mrk_json, ".pts": pts}

# A transform file (Documentation/TransformFile.md): one step, one centre.
TRANSFORM = {
    "format": "foldfree-composite-map", "formatVersion": 1, "dimension": 3, "coordinateSystem": "LPS",
    "units": "mm", "metadata": {},
    "steps": [{"stepLength": 0.5, "kernel": {"type": "wendland", "support": 30.0}, "centres": [[0.0, 0.0, 0.0]],
               "weights": [[1.0, 0.0, 0.0]], "affineMatrix": [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]],
               "translation": [0.0, 0.0, 0.0]}],
}


def transform(**changes):
    """The transform file with members of its first step (or the top level, with a `top_` prefix) replaced."""
    document = json.loads(json.dumps(TRANSFORM))
    for key, value in changes.items():
        if key.startswith("top_"):
            document[key[4:]] = value
        else:
            document["steps"][0][key] = value
    return json.dumps(document, indent=1)


# A closed cube surface (12 triangles, outward), and its landmarks: corners hold, one moves.
CUBE_POINTS = [(-5, -5, -5), (5, -5, -5), (5, 5, -5), (-5, 5, -5), (-5, -5, 5), (5, -5, 5), (5, 5, 5), (-5, 5, 5)]
CUBE_FACES = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4), (1, 2, 6), (1, 6, 5), (2, 3, 7),
              (2, 7, 6), (3, 0, 4), (3, 4, 7)]
CUBE_PAIRS = PAIRS_HEADER + "-5,-5,-5,-5,-5,-5\n5,5,-5,5,5,-5\n5,-5,5,5,-5,5\n-5,5,5,-5,5,5\n0,0,0,1,0.5,0\n"
# A planar 3 x 3 grid of points in z = 0, 8 triangles (disk-like), for texmap and deform2d --mesh.
SQUARE_POINTS = [(x, y, 0) for y in range(3) for x in range(3)]
SQUARE_FACES = [(0, 1, 4), (0, 4, 3), (1, 2, 5), (1, 5, 4), (3, 4, 7), (3, 7, 6), (4, 5, 8), (4, 8, 7)]


def off(points, faces, header="OFF"):
    return "%s\n%d %d 0\n" % (header, len(points), len(faces)) + "".join("%s %s %s\n" % p for p in points) + "".join(
        "3 %d %d %d\n" % f for f in faces)


def obj(points, faces):
    return "".join("v %s %s %s\n" % p for p in points) + "".join("f %d %d %d\n" % (a + 1, b + 1, c + 1)
                                                                  for a, b, c in faces)


def ply(points, faces, vertex_count=None):
    return ("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
            "element face %d\nproperty list uchar int vertex_indices\nend_header\n"
            % (len(points) if vertex_count is None else vertex_count, len(faces))
            + "".join("%s %s %s\n" % p for p in points) + "".join("3 %d %d %d\n" % f for f in faces))


def normal(points, face):
    """The unit normal of a triangle (0 0 1 where a corner is not a finite number)."""
    try:
        a, b, c = ([float(x) for x in points[i]] for i in face)
    except ValueError:
        return (0.0, 0.0, 1.0)
    if not all(math.isfinite(x) for x in a + b + c):
        return (0.0, 0.0, 1.0)
    u, v = [b[k] - a[k] for k in range(3)], [c[k] - a[k] for k in range(3)]
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    length = math.sqrt(sum(x * x for x in n)) or 1
    return tuple(x / length for x in n)


def stl_ascii(points, faces):
    body = "".join("facet normal %s %s %s\nouter loop\n" % normal(points, f)
                   + "".join("vertex %s %s %s\n" % points[i] for i in f) + "endloop\nendfacet\n" for f in faces)
    return "solid probe\n" + body + "endsolid probe\n"


def stl_binary(points, faces, count=None, value=None):
    """A binary STL; `value` replaces every coordinate (e.g. NaN)."""
    blob = b"probe".ljust(80, b"\0") + struct.pack("<I", len(faces) if count is None else count)
    for f in faces:
        corners = [c for i in f for c in points[i]]
        blob += struct.pack("<12fH", *(normal(points, f) + tuple(value if value is not None else c for c in corners)),
                            0)
    return blob


def vtk_xml(kind, points, cells, npoints=None, types=None):
    """An ASCII VTK XML file: PolyData (.vtp, triangles) or UnstructuredGrid (.vtu, tetrahedra by default)."""
    coordinates = " ".join("%s %s %s" % p for p in points)
    connectivity = " ".join(" ".join(map(str, c)) for c in cells)
    offsets = " ".join(str(sum(len(c) for c in cells[:i + 1])) for i in range(len(cells)))
    n = len(points) if npoints is None else npoints
    if kind == "PolyData":
        piece = ('<Piece NumberOfPoints="%d" NumberOfVerts="0" NumberOfLines="0" NumberOfStrips="0" '
                 'NumberOfPolys="%d">' % (n, len(cells)))
        topology = "Polys"
        cell_types = ""
    else:
        piece = '<Piece NumberOfPoints="%d" NumberOfCells="%d">' % (n, len(cells))
        topology = "Cells"
        cell_types = '<DataArray type="UInt8" Name="types" format="ascii">%s</DataArray>\n' % " ".join(
            str(t) for t in (types or [10] * len(cells)))
    return ('<?xml version="1.0"?>\n<VTKFile type="%s" version="0.1" byte_order="LittleEndian">\n<%s>\n%s\n'
            '<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">%s</DataArray></Points>\n'
            '<%s>\n<DataArray type="Int64" Name="connectivity" format="ascii">%s</DataArray>\n'
            '<DataArray type="Int64" Name="offsets" format="ascii">%s</DataArray>\n%s</%s>\n</Piece>\n</%s>\n'
            '</VTKFile>\n' % (kind, kind, piece, coordinates, topology, connectivity, offsets, cell_types, topology,
                              kind))


SURFACE_WRITERS = {
    ".off": off, ".obj": obj, ".ply": ply, ".stl": stl_ascii,
    ".vtp": lambda points, faces: vtk_xml("PolyData", points, faces),
}
# Five points, two positive tetrahedra, for .vtu and TetGen .node/.ele.
TET_POINTS = [(-5, -5, -5), (5, -5, -5), (-5, 5, -5), (-5, -5, 5), (5, 5, 5)]
TETS = [(0, 1, 2, 3), (1, 2, 3, 4)]
NODE = "5 3 0 0\n" + "".join("%d %s %s %s\n" % ((i + 1,) + p) for i, p in enumerate(TET_POINTS))
ELE = "2 4 0\n" + "".join("%d %d %d %d %d\n" % ((i + 1,) + tuple(k + 1 for k in t)) for i, t in enumerate(TETS))
# texmap: vertex 4 (the middle of the square) to the middle of the texture; deform2d: a pixel moves, corners hold.
UV = "vertex,u,v\n4,0.6,0.5\n"
IMAGE_XY = "x,y,target_x,target_y\n32,32,34,33\n0,0,0,0\n63,0,63,0\n0,63,0,63\n63,63,63,63\n"
MESH_XY = "x,y,target_x,target_y\n1,1,1.2,1.1\n0,0,0,0\n2,2,2,2\n"


def truncated(blob, fraction=0.5):
    blob = blob.encode() if isinstance(blob, str) else blob
    return blob[: int(len(blob) * fraction)]


def garbage(size=4096):
    """Reproducible noise (a fixed seed, so a failure reproduces)."""
    out, state = bytearray(), 12345
    while len(out) < size:
        state = (state * 1103515245 + 12345) & 0x7FFFFFFF
        out.append(state >> 16 & 0xFF)
    return bytes(out)



def with_nul(text):
    """The text with a NUL byte at the start of its second line (the first field of the first data row)."""
    return text.replace("\n", "\n\0", 1)


# ----------------------------------------------------------------------------------------------------------------
# Hostile variants of each kind of input file: (label, file name, {file: content}, expectation). The expectation is
# REFUSED (refused, naming the file), a tuple of strings the message must hold, ACCEPT or EITHER. `core=True` gives
# the short list used where the same reader was already probed in full through another command.
# ----------------------------------------------------------------------------------------------------------------

REFUSED = "refused"


def common_variants(name, valid, core=False, cut=REFUSED):
    """What every reader must survive: a folder, noise; in full also no file, an empty file, a file cut in half
    (`cut` is EITHER for plain text, where the first half of a file can be a valid file)."""
    if core:
        return [("is a folder", name, {name: FOLDER}, REFUSED), ("noise", name, {name: garbage()}, REFUSED)]
    return [
        ("missing", name, {}, REFUSED),
        ("is a folder", name, {name: FOLDER}, REFUSED),
        ("empty", name, {name: b""}, REFUSED),
        ("noise", name, {name: garbage()}, REFUSED),
        ("cut in half", name, {name: truncated(valid)}, cut),
    ]


def line_end_variants(name, valid, core=False):
    """A byte-order mark and CR-only line ends must be accepted by every text reader (and CRLF, in full)."""
    return [(how, name, {name: mark(valid, how)}, ACCEPT) for how in (LINE_ENDS[:2] if core else LINE_ENDS)]


def scalar_image_variants(core=False, nan=True):
    """3-D scalar images in every format foldfree reads; in full the header lies of each format."""
    mha, nii, niigz, nrrd_name = "hostile.mha", "hostile.nii", "hostile.nii.gz", "hostile.nrrd"
    float_ball = [float(v) for v in BALL]
    nan_mha = meta_image(floats(with_value(float_ball, MIDDLE, float("nan"))), "MET_FLOAT")
    out = common_variants(mha, meta_image(), core) + [
        ("lies about its size", mha, {mha: meta_image(dims=(100000, 100000, 100000))}, REFUSED),
        ("spacing 0", mha, {mha: meta_image(spacing="0 1 1")}, REFUSED),
        ("cut .nii.gz", niigz, {niigz: truncated(nifti(gz=True), 0.9)}, REFUSED),
    ]
    if nan:
        out.append(("NaN voxel", mha, {mha: nan_mha}, REFUSED))
    if core:
        return out
    return out + [
        ("inf voxel", mha, {mha: meta_image(floats(with_value(float_ball, MIDDLE, float("inf"))), "MET_FLOAT")},
         REFUSED),
        ("DimSize 0", mha, {mha: meta_image(dims=(0, 24, 24))}, REFUSED),
        ("NDims 9", mha, {mha: meta_image(ndims=9)}, REFUSED),
        ("ElementType unknown", mha, {mha: meta_image(element="MET_NONSENSE")}, REFUSED),
        # ITK takes a negative spacing as a flipped axis: a valid grid, on which these landmarks lie outside.
        ("spacing -1", mha, {mha: meta_image(spacing="-1 1 1")}, EITHER),
        ("spacing nan", mha, {mha: meta_image(spacing="nan 1 1")}, REFUSED),
        ("spacing 1e309", mha, {mha: meta_image(spacing="1e309 1 1")}, REFUSED),
        ("offset nan", mha, {mha: meta_image(offset="nan 0 0")}, REFUSED),
        ("direction singular", mha, {mha: meta_image(matrix="0 0 0 0 0 0 0 0 0")}, REFUSED),
        ("direction nan", mha, {mha: meta_image(matrix="nan 0 0 0 1 0 0 0 1")}, REFUSED),
        ("header only", mha, {mha: meta_image(data=b"")}, REFUSED),
        ("data file missing", mha, {mha: meta_image(data_file="absent.raw")}, ("absent.raw",)),
        ("compressed noise", mha, {mha: meta_image(data=garbage(2000), extra="CompressedData = True\n")}, REFUSED),
        ("short data", nii, {nii: truncated(nifti(), 0.5)}, REFUSED),
        ("NaN voxel", nii, {nii: nifti(floats(with_value(float_ball, MIDDLE, float("nan"))), 16, 32)}, REFUSED),
        ("qform, pixdim 0", nii, {nii: nifti(pixdim=(0, 1, 1), qform=True)}, REFUSED),
        ("qform, pixdim nan", nii, {nii: nifti(pixdim=(float("nan"), 1, 1), qform=True)}, REFUSED),
        ("dims lie", nii, {nii: nifti(dims=(30000, 30000, 30000))}, REFUSED),
        ("datatype unknown", nii, {nii: nifti(datatype=9999)}, REFUSED),
        ("vox_offset past the end", nii, {nii: nifti(vox_offset=1e9)}, REFUSED),
        ("sform nan", nii, {nii: nifti(sform=((float("nan"), 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0)))}, REFUSED),
        ("noise", niigz, {niigz: gzip.compress(garbage(), mtime=0)}, REFUSED),
        ("NaN voxel", niigz, {niigz: nifti(floats(with_value(float_ball, MIDDLE, float("nan"))), 16, 32, gz=True)},
         REFUSED),
        ("sizes lie", nrrd_name, {nrrd_name: nrrd(sizes="240 240 240")}, REFUSED),
        ("encoding unknown", nrrd_name, {nrrd_name: nrrd(encoding="nonsense")}, REFUSED),
        ("direction nan", nrrd_name, {nrrd_name: nrrd(directions="(nan,0,0) (0,1,0) (0,0,1)")}, REFUSED),
    ]


def field_variants():
    """Displacement fields (3-vectors per voxel)."""
    niigz, nii, mha = "hostile.nii.gz", "hostile.nii", "hostile.mha"
    field_mha = lambda values, **kw: meta_image(floats(values), "MET_FLOAT", channels=3, **kw)
    return common_variants(niigz, nifti(floats(FIELD), 16, 32, vector=True, gz=True)) + [
        ("scalar image", mha, {mha: meta_image()}, REFUSED),
        ("4 components", mha, {mha: meta_image(floats([0.0] * 4 * VOXELS), "MET_FLOAT", channels=4)}, REFUSED),
        ("short data", nii, {nii: truncated(nifti(floats(FIELD), 16, 32, vector=True), 0.6)}, REFUSED),
        ("DimSize 0", mha, {mha: meta_image(b"", "MET_FLOAT", channels=3, dims=(0, 24, 24))}, REFUSED),
        ("NaN vector", niigz, {niigz: nifti(floats(with_value(FIELD, 3 * MIDDLE, float("nan"))), 16, 32, vector=True,
                                            gz=True)}, REFUSED),
        ("inf vector", mha, {mha: field_mha(with_value(FIELD, 3 * MIDDLE + 1, float("inf")))}, REFUSED),
        ("lies about its size", mha,
         {mha: meta_image(floats(FIELD), "MET_FLOAT", channels=3, dims=(3000000, 3000000, 3000000))}, REFUSED),
        ("spacing 0", mha, {mha: field_mha(FIELD, spacing="1 0 1")}, REFUSED),
        ("spacing nan", mha, {mha: field_mha(FIELD, spacing="1 nan 1")}, REFUSED),
        ("direction singular", mha, {mha: field_mha(FIELD, matrix="1 0 0 1 0 0 0 0 1")}, REFUSED),
        # Finite but enormous displacements: det J overflows a float; an exit 0 must not write inf.
        ("displacements 1e30", mha, {mha: field_mha([v * 1e30 for v in FIELD])}, EITHER, "(?i)disk"),
    ]


def png_variants(core=False):
    name = "hostile.png"
    valid = png()
    bad_crc = bytearray(valid)
    bad_crc[29] ^= 0xFF  # the IHDR chunk's CRC
    out = common_variants(name, valid, core) + [
        ("signature only", name, {name: valid[:8]}, REFUSED),
        ("IDAT cut", name, {name: valid[:70]}, REFUSED),
        ("declares 100000^2", name, {name: png(ihdr=(100000, 100000))}, REFUSED),
        ("bad CRC", name, {name: bytes(bad_crc)}, REFUSED),
    ]
    if core:
        return out
    return out + [
        ("width 0", name, {name: png(ihdr=(0, 64))}, REFUSED),
        ("bit depth 7", name, {name: png(depth=7)}, REFUSED),
        ("palette without PLTE", name, {name: png(colour=3)}, REFUSED),
        ("no IEND", name, {name: valid[:-12]}, REFUSED),
        ("16-bit grey", name, {name: png(depth=16)}, EITHER),
        ("interlaced", name, {name: png(interlace=1, rows=interlaced_rows())}, ACCEPT),  # valid: Adam7 passes
    ]


def pair_variants(core=False, valid=PAIRS):
    """Landmark pair CSVs (fixed_*, moving_* columns)."""
    name = "hostile.csv"
    rows = lambda *extra: PAIRS_HEADER + CORNERS + "".join(extra)
    out = common_variants(name, valid, core, cut=EITHER) + line_end_variants(name, valid, core) + [
        ("value nan", name, {name: rows("0,0,nan,1,1,1\n")}, REFUSED),
        ("value 1e309", name, {name: rows("0,0,1e309,1,1,1\n")}, REFUSED),
        # 1-based: the header is line 1, the bad row the 6th line of the file.
        ("line number of a bad row", name, {name: rows("0,0,0,1,1,oops\n")}, (name, "line 6")),
        # points counted from 1, as the rows below the header
        ("coincident fixed points", name, {name: rows("0,0,0,1,1,1\n0,0,0,2,2,2\n")}, (name, "5 and 6")),
    ]
    if core:
        return out
    out += [("value %s" % value, name, {name: rows("0,0,%s,1,1,1\n" % value)}, REFUSED)
            for value in ("inf", "-inf")]
    return out + [
        ("NUL in a number", name, {name: with_nul(valid)}, REFUSED),
        ("header only", name, {name: PAIRS_HEADER}, REFUSED),
        ("short row", name, {name: rows("0,0,0,1\n")}, REFUSED),
        ("no moving_z column", name, {name: PAIRS_HEADER.replace(",moving_z", "") + "0,0,0,1,1\n"}, REFUSED),
        ("comments and blank lines", name, {name: "# a comment\n\n" + valid.replace(CORNERS, CORNERS + "\n")},
         ACCEPT),
        ("BOM and CRLF", name, {name: b"\xef\xbb\xbf" + mark(valid, "CRLF")}, ACCEPT),
        ("1e300 mm", name, {name: rows("0,0,1e300,1,1,1\n")}, EITHER, "coincide"),  # they do not
    ]


def single_set_variants(ext, points=FIXED_POINTS, core=False):
    """One landmark set in a single-set format (.fcsv .mrk.json .csv .txt .pts)."""
    name = "hostile" + ext
    write = SINGLE_SET[ext]
    valid = write(points)
    bad_row = lambda value: write(points[:2] + [(1, value, 1)] + points[3:])  # the third point
    out = [("is a folder", name, {name: FOLDER}, REFUSED), ("NaN coordinate", name, {name: bad_row("nan")}, REFUSED)]
    if ext == ".mrk.json":
        out.append(("BOM", name, {name: mark(valid, "BOM")}, ACCEPT))  # RFC 8259 lets a parser ignore it
    else:
        out += line_end_variants(name, valid, core=True)
    if core:
        return out
    plain = ext in (".csv", ".txt")
    out += [
        ("missing", name, {}, REFUSED),
        ("empty", name, {name: b""}, REFUSED),
        ("noise", name, {name: garbage()}, REFUSED),
        ("cut in half", name, {name: truncated(valid)}, EITHER if plain else REFUSED),
        ("1e309 coordinate", name, {name: bad_row("1e309")}, REFUSED),
        ("text in a number", name, {name: bad_row("zero")}, REFUSED),
    ]
    if ext == ".mrk.json":
        document = json.loads(valid)
        document["markups"][0]["controlPoints"][2]["position"] = [1, float("nan"), 1]
        nan_literal = json.dumps(document)  # Python writes NaN, which JSON does not have
        document["markups"][0]["controlPoints"][2]["position"] = [1, 1]
        out += [
            ("deep nesting", name, {name: "[" * 100000 + "]" * 100000}, REFUSED),
            ("NaN literal", name, {name: nan_literal}, REFUSED),
            ("two-number position", name, {name: json.dumps(document)}, REFUSED),
            ("unit um", name, {name: mrk_json(points, units="um")}, REFUSED),
            ("position not defined", name, {name: mrk_json(points, status="missing")}, REFUSED),
            ("no markups", name, {name: '{"markups": []}'}, REFUSED),
        ]
    else:
        out += [("CRLF", name, {name: mark(valid, "CRLF")}, ACCEPT), ("NUL in a number", name,
                                                                      {name: with_nul(valid)}, REFUSED)]
    if ext == ".fcsv":
        out += [("CoordinateSystem IJK", name, {name: fcsv(points, system="IJK")}, REFUSED),
                ("columns without x", name, {name: valid.replace("id,x,y", "id,q,y")}, REFUSED),
                ("line number of a bad row", name, {name: bad_row("bad")}, (name, "line 6"))]
    if ext == ".pts":
        out += [("count 2000000000", name, {name: pts(points, count=2000000000)}, REFUSED),
                ("count -1", name, {name: pts(points, count=-1)}, REFUSED),
                ("count larger than the lines", name, {name: pts(points, count=9)}, REFUSED),
                ("line number of a bad row", name, {name: bad_row("bad")}, (name, "line 5"))]
    if plain:
        out += [("header only", name, {name: "x,y,z\n"}, REFUSED),
                ("line number of a bad row", name, {name: bad_row("bad")}, (name, "line 4"))]
    return out


def transform_variants():
    name = "hostile.json"
    valid = transform()
    return common_variants(name, valid) + [
        ("BOM", name, {name: mark(valid, "BOM")}, ACCEPT),
        ("CR line ends", name, {name: mark(valid, "CR")}, ACCEPT),
        ("not JSON", name, {name: "{not json"}, REFUSED),
        ("deep nesting", name, {name: "[" * 100000 + "]" * 100000}, REFUSED),
        ("formatVersion 2", name, {name: transform(top_formatVersion=2)}, REFUSED),
        ("dimension 4", name, {name: transform(top_dimension=4)}, REFUSED),
        ("dimension 1e400", name, {name: valid.replace('"dimension": 3', '"dimension": 1e400')}, REFUSED),
        ("coordinateSystem RAS", name, {name: transform(top_coordinateSystem="RAS")}, REFUSED),
        ("stepLength 0", name, {name: transform(stepLength=0)}, REFUSED),
        ("stepLength 2", name, {name: transform(stepLength=2)}, REFUSED),
        ("stepLength NaN literal", name, {name: transform(stepLength=float("nan"))}, REFUSED),
        ("weight 1e999", name, {name: transform(weights=[[1e999, 0, 0]]).replace("Infinity", "1e999")}, REFUSED),
        ("support -1", name, {name: transform(kernel={"type": "wendland", "support": -1})}, REFUSED),
        ("weights count mismatch", name, {name: transform(weights=[[1, 0, 0], [0, 1, 0]])}, REFUSED),
        # Finite in the file, overflowing in use: the mapped points are infinite and must not be written.
        ("weights 1e308", name, {name: transform(weights=[[1e308, 1e308, 1e308]], translation=[1e308, 1e308, 1e308],
                                                 stepLength=1)}, EITHER),
    ]


def surface_variants(ext, points=CUBE_POINTS, faces=CUBE_FACES, core=False):
    """Triangle surfaces in .off .obj .ply .stl .vtp."""
    name = "hostile" + ext
    write = lambda p=points, f=faces: SURFACE_WRITERS[ext](p, f)
    valid = write()
    first_point = lambda value: write([(0, value, 0)] + list(points[1:]))
    out = common_variants(name, valid, core or ext != ".off", cut=EITHER if ext in (".obj", ".stl") else REFUSED) + [
        ("NaN vertex", name, {name: first_point("nan")}, REFUSED),
    ]
    if ext != ".stl":  # STL has no vertex indices
        out.append(("index out of range", name, {name: write(points, [(0, 2, 99)] + list(faces[1:]))}, REFUSED))
    if ext in (".off", ".obj", ".ply"):
        out.append(("text in a number", name, {name: first_point("zero")}, REFUSED))
    if ext in (".off", ".obj"):
        out += line_end_variants(name, valid, core=True)
    if core:
        return out
    out.append(("1e309 vertex", name, {name: first_point("1e309")}, REFUSED))
    counts = "%d %d 0" % (len(points), len(faces))
    first_face = "3 %d %d %d\n" % faces[0]
    if ext == ".off":
        out += [
            ("CRLF", name, {name: mark(valid, "CRLF")}, ACCEPT),
            ("comments", name, {name: valid.replace("\n", "\n# comment\n", 2)}, ACCEPT),
            ("NUL in a number", name, {name: with_nul(valid)}, REFUSED),
            ("huge counts", name, {name: "OFF\n2000000000 2000000000 0\n0 0 0\n"}, REFUSED),
            ("negative index", name, {name: write(points, [(0, 2, -1)] + list(faces[1:]))}, REFUSED),
            ("inf vertex", name, {name: first_point("inf")}, REFUSED),
            ("face of 2 corners", name, {name: valid.replace(first_face, "2 %d %d\n" % faces[0][:2])}, REFUSED),
            ("face of 2e9 corners", name, {name: valid.replace(first_face, "2000000000" + first_face[1:])}, REFUSED),
            ("fewer vertices than declared", name, {name: valid.replace(counts, "%d %d 0" % (len(points) + 1,
                                                                                             len(faces)))}, REFUSED),
            ("index out of range names its line", name, {name: write(points, list(faces[:2]) + [(0, 2, 99)] +
                                                                 list(faces[3:]))},
             (name, "line %d" % (3 + len(points) + 2))),
        ]
    elif ext == ".obj":
        first_face = "f %d %d %d\n" % tuple(i + 1 for i in faces[0])
        out += [
            ("index 0", name, {name: valid.replace(first_face, "f 0" + first_face[3:])}, REFUSED),
            ("relative index out of range", name, {name: valid.replace(first_face, "f -99" + first_face[3:])},
             REFUSED),
            ("texture index absent", name, {name: valid.replace(first_face, "f %d/9 %d/9 %d/9\n" % tuple(
                i + 1 for i in faces[0]))}, REFUSED),
            ("no faces", name, {name: "".join("v %s %s %s\n" % p for p in points)}, REFUSED),
        ]
    elif ext == ".ply":
        out += [
            ("header lies", name, {name: ply(points, faces, vertex_count=2000000000)}, REFUSED),
            ("format unknown", name, {name: valid.replace("format ascii", "format sideways")}, REFUSED),
            ("binary cut", name, {name: valid.replace("format ascii", "format binary_little_endian").split(
                "end_header\n")[0] + "end_header\n" + "\0" * 20}, REFUSED),
        ]
    elif ext == ".stl":
        binary = stl_binary(points, faces)
        out += [
            ("binary", name, {name: binary}, ACCEPT),
            ("binary count lies", name, {name: stl_binary(points, faces, count=1000000)}, REFUSED),
            ("binary NaN", name, {name: stl_binary(points, faces, value=float("nan"))}, REFUSED),
            ("binary cut", name, {name: binary[:300]}, REFUSED),
        ]
    elif ext == ".vtp":
        out += [
            ("connectivity negative", name, {name: write(points, [(0, 2, -5)] + list(faces[1:]))}, REFUSED),
            ("NumberOfPoints lies", name, {name: vtk_xml("PolyData", points, faces, npoints=4)}, REFUSED),
            ("offsets past the connectivity", name, {name: valid.replace(">3 6 9", ">3 600 9")}, REFUSED),
            ("not XML", name, {name: "VTKFile PolyData\n"}, REFUSED),
            ("an UnstructuredGrid", name, {name: vtk_xml("UnstructuredGrid", TET_POINTS, TETS)}, REFUSED),
        ]
    return out


def nan_vertex(ext, points=CUBE_POINTS, faces=CUBE_FACES):
    """The one variant of a surface format whose reader was probed in full through smooth."""
    return [v for v in surface_variants(ext, points, faces, core=True) if v[0] == "NaN vertex"]


def tet_mesh_variants():
    """Tetrahedral meshes: .vtu and TetGen .node/.ele."""
    vtu, node, ele = "hostile.vtu", "hostile.node", "hostile.ele"
    grid = lambda points=TET_POINTS, cells=TETS, **kw: vtk_xml("UnstructuredGrid", points, cells, **kw)
    pair = lambda node_text, ele_text: {node: node_text, ele: ele_text}
    return common_variants(vtu, grid()) + [
        ("NaN point", vtu, {vtu: grid([("nan", 0, 0)] + TET_POINTS[1:])}, REFUSED),
        ("index out of range", vtu, {vtu: grid(cells=[(0, 1, 2, 99), TETS[1]])}, REFUSED),
        ("triangle cells", vtu, {vtu: grid(cells=[(0, 1, 2), (1, 2, 3)], types=[5, 5])}, REFUSED),
        ("NumberOfPoints lies", vtu, {vtu: grid(npoints=50)}, REFUSED),
        ("flat tetrahedron", vtu, {vtu: grid(TET_POINTS + [(0, 0, -5)], [TETS[0], (0, 1, 2, 5)])}, REFUSED),
        ("inverted tetrahedron", vtu, {vtu: grid(cells=[(1, 0, 2, 3), TETS[1]])}, EITHER),
        ("valid", node, pair(NODE, ELE), ACCEPT),
        ("CR line ends", node, pair(mark(NODE, "CR"), mark(ELE, "CR")), ACCEPT),
        ("BOM", node, pair(mark(NODE, "BOM"), mark(ELE, "BOM")), ACCEPT),
        (".ele missing", node, {node: NODE}, (ele,)),
        (".ele is a folder", node, {node: NODE, ele: FOLDER}, (ele,)),
        (".ele index 9", node, pair(NODE, "1 4 0\n1 1 2 3 9\n"), (ele,)),
        (".ele index 0 of 1-based nodes", node, pair(NODE, "1 4 0\n1 0 2 3 4\n"), (ele,)),
        (".ele count 2e9", node, pair(NODE, "2000000000 4 0\n1 1 2 3 4\n"), (ele,)),
        (".ele count -1", node, pair(NODE, "-1 4 0\n1 1 2 3 4\n"), (ele,)),
        (".ele text", node, pair(NODE, "1 4 0\n1 1 two 3 4\n"), (ele,)),
        ("cut", node, pair("5 3 0 0\n1 0 0 0\n", ELE), REFUSED),
        ("NaN", node, pair(NODE.replace("1 -5 -5 -5", "1 nan -5 -5"), ELE), REFUSED),
        ("1e309", node, pair(NODE.replace("1 -5 -5 -5", "1 1e309 -5 -5"), ELE), REFUSED),
        ("count 2e9", node, pair(NODE.replace("5 3 0 0", "2000000000 3 0 0"), ELE), REFUSED),
    ]


def uv_variants():
    """texmap constraints: vertex,u,v with 0-based vertex indices of the mesh."""
    name, header = "hostile.csv", "vertex,u,v\n"
    out = common_variants(name, UV, cut=EITHER) + line_end_variants(name, UV) + [
        ("NUL in a number", name, {name: with_nul(UV)}, REFUSED),
        ("header only", name, {name: header}, REFUSED),
        ("vertex out of range", name, {name: header + "99,0.5,0.5\n"}, REFUSED),
        ("vertex -1", name, {name: header + "-1,0.5,0.5\n"}, REFUSED),
        ("vertex 1.5", name, {name: header + "1.5,0.5,0.5\n"}, REFUSED),
        ("vertex beyond 64 bits", name, {name: header + HUGE_INTEGER + ",0.5,0.5\n"}, REFUSED),
        ("one vertex two targets", name, {name: header + "4,0.6,0.5\n4,0.4,0.5\n"}, REFUSED),
        ("two vertices one target", name, {name: header + "4,0.6,0.5\n0,0.6,0.5\n"}, REFUSED),
        ("u outside [0,1]", name, {name: header + "4,5,0.5\n"}, REFUSED),
        ("line number of a bad row", name, {name: header + "4,0.6,0.5\n3,0.1,zero\n"}, (name, "line 3")),
    ]
    return out + [("u %s" % value, name, {name: header + "4,%s,0.5\n" % value}, REFUSED) for value in NONFINITE]


def xy_variants(valid=IMAGE_XY, core=False):
    """deform2d constraints: x,y,target_x,target_y."""
    name, header = "hostile.csv", "x,y,target_x,target_y\n"
    out = common_variants(name, valid, core, cut=EITHER) + line_end_variants(name, valid, core) + [
        ("line number of a bad row", name, {name: valid + "5,5,5,zero\n"}, (name, "line %d" % (valid.count("\n") + 1))),
    ]
    out += [("target %s" % value, name, {name: valid + "5,5,%s,5\n" % value}, REFUSED)
            for value in (("nan", "1e309") if core else NONFINITE)]
    if core:
        return out
    return out + [
        ("NUL in a number", name, {name: with_nul(valid)}, REFUSED),
        ("header only", name, {name: header}, REFUSED),
        ("short row", name, {name: valid + "5,5,5\n"}, REFUSED),
        ("one point two targets", name, {name: valid + "5,5,6,6\n5,5,4,4\n"}, REFUSED),
        ("source outside the image", name, {name: valid + "500,500,5,5\n"}, REFUSED),
        ("target 1e300", name, {name: valid + "5,5,1e300,5\n"}, EITHER, "coincide"),
    ]


def vdb_variants(valid):
    name = "hostile.vdb"
    return common_variants(name, valid) + [
        ("magic then noise", name, {name: valid[:8] + garbage(2000)}, REFUSED),
        ("cut at 95 %", name, {name: truncated(valid, 0.95)}, REFUSED),
        ("cut after the header", name, {name: valid[:64]}, REFUSED),
    ]


# ----------------------------------------------------------------------------------------------------------------
# The subcommands: a valid base run each, its outputs, and how a case is derived from it.
# ----------------------------------------------------------------------------------------------------------------

def base_files(vdb):
    """Every valid input a base run uses (each case's folder gets the ones its command line names)."""
    return {
        "moving.mha": meta_image(),
        "reference.mha": meta_image(),
        "ball.mha": meta_image(),
        "mask.mha": meta_image(),
        "detj.mha": meta_image(floats([1.0] * VOXELS), "MET_FLOAT"),
        "moving.nii": nifti(),
        "moving.nii.gz": nifti(gz=True),
        "moving.nrrd": nrrd(),
        "moving.vdb": vdb,
        "field.nii.gz": nifti(floats(FIELD), 16, 32, vector=True, gz=True),
        "pairs.csv": PAIRS,
        "fixed.fcsv": fcsv(FIXED_POINTS), "moving.fcsv": fcsv(MOVING_POINTS),
        "fixed.mrk.json": mrk_json(FIXED_POINTS), "moving.mrk.json": mrk_json(MOVING_POINTS),
        "fixed.csv": point_csv(FIXED_POINTS), "moving.csv": point_csv(MOVING_POINTS),
        "fixed.txt": point_csv(FIXED_POINTS), "moving.txt": point_csv(MOVING_POINTS),
        "fixed.pts": pts(FIXED_POINTS), "moving.pts": pts(MOVING_POINTS),
        "points.csv": point_csv(FIXED_POINTS),
        "index.pts": pts([(1, 2, 3), (4, 5, 6)], kind="index"),
        "t.json": transform(),
        "g.png": png(),
        "cube.off": off(CUBE_POINTS, CUBE_FACES),
        "after.off": off(CUBE_POINTS[:6] + [(6, 5.5, 5)] + CUBE_POINTS[7:], CUBE_FACES),
        "cube.csv": CUBE_PAIRS,
        "sq.off": off(SQUARE_POINTS, SQUARE_FACES),
        "uv.csv": UV,
        "xy.csv": IMAGE_XY,
        "shape-xy.csv": "x,y,target_x,target_y\n32,32,34,33\n20,20,20,20\n44,44,44,44\n20,44,20,44\n",
        "mesh-xy.csv": MESH_XY,
        "frames/a.png": png(), "frames/b.png": png(),
    }


BASES = {
    "warp": ["warp", "-m", "moving.mha", "-l", "pairs.csv", "-o", "out.nii.gz", "-r", "report.json", "-q"],
    "transform-points": ["transform-points", "-t", "t.json", "-p", "points.csv", "-o", "mapped.csv", "-q"],
    "jacobian": ["jacobian", "-i", "field.nii.gz", "-j", "detj.nii.gz", "-r", "report.json", "-q"],
    "isosurface": ["isosurface", "-i", "ball.mha", "--label", "1", "-o", "surface.vtp", "-r", "report.json"],
    "texmap": ["texmap", "--mesh", "sq.off", "--constraints", "uv.csv", "-o", "tex.obj", "-r", "report.json", "-q"],
    "deform2d": ["deform2d", "--image", "g.png", "--constraints", "xy.csv", "-o", "deformed.png", "-r", "report.json",
                 "-q"],
    "magnify": ["magnify", "--image", "g.png", "--roi", "28", "28", "8", "8", "-o", "magnified.png", "-r",
                "report.json", "-q"],
    "partition": ["partition", "--before", "cube.off", "-l", "cube.csv", "-o", "regions.vtp", "-r", "report.json"],
    "smooth": ["smooth", "--mesh", "cube.off", "-o", "smoothed.off", "-r", "report.json"],
    "skinslide": ["skinslide", "--before", "cube.off", "-l", "cube.csv", "-o", "slid.off", "-r", "report.json"],
    "tetwarp": ["tetwarp", "--mesh", "cube.off", "-l", "cube.csv", "-o", "tets.vtu", "-r", "report.json", "-q"],
    "demo": ["demo", "-l", "pairs.csv", "--grid-size", "5", "-r", "report.json", "-q"],
}

# Output options of each subcommand with a valid file name for each. --png of isosurface, partition and skinslide
# and texmap's --render need an X display, which the probe does not have: they are only checked to be refused cleanly.
OUTPUTS = {
    "warp": {"-o": "out.nii.gz", "-d": "field-out.nii.gz", "--inverse-displacement-field": "inverse.nii.gz",
             "-j": "jacobian.nii.gz", "-t": "transform.json", "-r": "report.json"},
    "transform-points": {"-o": "mapped.csv"},
    "jacobian": {"-j": "detj.nii.gz", "--digital-image": "digital.nii.gz", "-r": "report.json"},
    "isosurface": {"-o": "surface.vtp", "-r": "report.json"},
    "texmap": {"-o": "tex.obj", "--png": "picture.png", "-r": "report.json"},
    "deform2d": {"-o": "deformed.png", "--png": "picture.png", "-r": "report.json"},
    "magnify": {"-o": "magnified.png", "--png": "picture.png", "-r": "report.json"},
    "partition": {"-o": "regions.vtp", "--write-after": "after-out.off", "-r": "report.json"},
    "smooth": {"-o": "smoothed.off", "-r": "report.json"},
    "skinslide": {"-o": "slid.off", "--write-after": "after-out.off", "-r": "report.json"},
    "tetwarp": {"-o": "tets.vtu", "--surfaces": "surfaces.vtp", "--tetrahedralization": "tetgen.vtu",
                "-r": "report.json", "--one-shot-output": "one-shot.vtu"},
    "demo": {"-r": "report.json"},
}
ALIAS_CHECKS = ("warp", "transform-points", "jacobian", "smooth", "tetwarp", "texmap")  # ./input, /path, a link
RENDERING_OUTPUTS = {"isosurface": "--png", "texmap": "--render", "partition": "--png", "skinslide": "--png"}
# Options an output needs before it is written at all.
OUTPUT_NEEDS = {("tetwarp", "--one-shot-output"): ["--compare-one-shot"]}
# Outputs whose extension picks the writer (an unknown one must be refused); reports and transforms are JSON
# whatever their name.
TYPED_OUTPUTS = {"-o", "-d", "--inverse-displacement-field", "-j", "--digital-image", "--png", "--write-after",
                 "--surfaces", "--tetrahedralization", "--one-shot-output"}
WRONG_REASON = r"(?i)no such file|disk full"  # for a folder that exists and may not be written
VALUE_COUNTS = {"--roi": 4, "--view": 3}  # options that take more than one value
FLAGS = {"-q", "-f", "--force", "--quiet", "--inverse", "--no-reroute", "--compare-one-shot", "--pair-by-order"}


def set_option(args, option, *values):
    """args with `option` set to `values` (replacing its current values, or appended)."""
    args = list(args)
    if option in args:
        at = args.index(option)
        args[at + 1:at + 1 + VALUE_COUNTS.get(option, 1)] = list(values)
    else:
        args += [option] + list(values)
    return args


def drop_option(args, option):
    args = list(args)
    if option in args:
        at = args.index(option)
        del args[at:at + 1 + VALUE_COUNTS.get(option, 1)]
    return args


def split_ext(name):
    for ext in (".nii.gz", ".mrk.json"):
        if name.endswith(ext):
            return name[: -len(ext)], ext
    return os.path.splitext(name)


class Case:
    """One run: `files` maps a relative path to its content (bytes, text, FOLDER, READ_ONLY_FOLDER, or
    ("link", target)); `args` may hold {case}, the case folder's absolute path; `expect` is ACCEPT, EITHER or a tuple
    of strings standard error must contain (the case must be refused)."""

    def __init__(self, name, args, expect, files, as_other_user=False, forbid=None):
        self.name, self.args, self.expect, self.files = name, list(args), expect, dict(files)
        # a regular expression the message must not match (a wrong reason, e.g. "disk full" for a read-only folder)
        self.forbid = forbid
        # root ignores file permissions: a read-only folder is only read-only to another user.
        self.as_other_user = as_other_user


class CaseList:
    """Collects cases; fills each one's folder with the base inputs its command line names."""

    def __init__(self, inputs):
        self.inputs = inputs
        self.cases = []

    def add(self, name, args, expect, files=None, **options):
        table = {path: content for path, content in self.inputs.items()
                 if path in args or (path.startswith("frames/") and "frames/*.png" in args)}
        table.update(files or {})
        self.cases.append(Case(name, args, expect, table, **options))

    def add_variants(self, command, option, variants, base=None, tag=""):
        """One case per hostile variant of the input `option`, named by the file's extension (and `tag` where one
        option reads several kinds of file)."""
        base = base or BASES[command]
        for label, name, files, expect, *forbid in variants:
            expect = (name,) if expect == REFUSED else expect
            kind = (tag + " " if tag else "") + split_ext(name)[1]
            self.add("%s %s %s %s" % (command, option, kind, label), set_option(base, option, name), expect, files,
                     forbid=forbid[0] if forbid else None)


def landmark_set_base(command, fixed_option, moving_option, ext):
    base = drop_option(BASES[command], "-l")
    return base + [fixed_option, "fixed" + ext, moving_option, "moving" + ext]


def add_input_cases(c, vdb):
    """Every reader of every subcommand: hostile contents of its file type."""
    # warp: the moving image in every format, the reference grid, the landmarks in every format.
    c.add_variants("warp", "-m", scalar_image_variants())
    c.add_variants("warp", "-m", vdb_variants(vdb))
    c.add_variants("warp", "--reference", scalar_image_variants(core=True, nan=False))
    c.add_variants("warp", "-l", pair_variants() + [
        ("landmark outside the image", "hostile.csv", {"hostile.csv": PAIRS_HEADER + CORNERS + "0,0,0,500,1,1\n"},
         REFUSED),
        ("coplanar landmarks", "hostile.csv",
         {"hostile.csv": PAIRS_HEADER + "0,0,0,1,0,0\n5,0,0,5,1,0\n0,5,0,0,5,1\n5,5,0,5,5,0\n"}, REFUSED)])
    for ext in (".fcsv", ".mrk.json", ".csv", ".txt", ".pts"):
        base = landmark_set_base("warp", "--fixed-landmarks", "--moving-landmarks", ext)
        # In full for the formats with a structure of their own; .csv and .txt share the reader of -l's header.
        full = ext in (".fcsv", ".mrk.json", ".pts")
        c.add_variants("warp", "--fixed-landmarks", single_set_variants(ext, FIXED_POINTS, core=not full), base)
        c.add_variants("warp", "--moving-landmarks", single_set_variants(ext, MOVING_POINTS, core=True)[1:2], base)
        if ext in (".fcsv", ".csv"):
            c.add("warp %s counts differ" % ext, set_option(base, "--moving-landmarks", "short" + ext),
                  ("short" + ext,), {"short" + ext: SINGLE_SET[ext](MOVING_POINTS[:4])})
        if ext in (".fcsv", ".mrk.json"):
            odd = SINGLE_SET[ext](MOVING_POINTS, labels=["p1", "p2", "p3", "p4", "q5"])  # one label renamed
            c.add("warp %s labels match in part" % ext, set_option(base, "--moving-landmarks", "odd" + ext), ("q5",),
                  {"odd" + ext: odd})
    c.add("warp --grid absent from the .vdb", set_option(BASES["warp"], "-m", "moving.vdb") + ["--grid", "absent"],
          ("absent",))
    # transform-points: the transform, the points in every format, the reference of .pts index points.
    c.add_variants("transform-points", "-t", transform_variants())
    for ext in (".fcsv", ".mrk.json", ".csv", ".txt", ".pts"):
        c.add_variants("transform-points", "-p", single_set_variants(ext, core=True))
    c.add("transform-points .pts index without --reference", set_option(BASES["transform-points"], "-p", "i.pts"),
          ("i.pts",), {"i.pts": pts(FIXED_POINTS, kind="index")})
    index_points = set_option(BASES["transform-points"], "-p", "index.pts") + ["--reference", "reference.mha"]
    c.add("transform-points baseline .pts index", index_points, ACCEPT)
    c.add_variants("transform-points", "--reference", scalar_image_variants(core=True, nan=False), index_points)
    # jacobian: the field and the mask.
    c.add_variants("jacobian", "-i", field_variants() + [("a .vdb", "moving.vdb", {"moving.vdb": vdb}, REFUSED)])
    c.add_variants("jacobian", "-m", scalar_image_variants(core=True, nan=False))
    c.add("jacobian -m on another grid", BASES["jacobian"] + ["-m", "small.mha"], ("small.mha",),
          {"small.mha": meta_image(bytes(8 * 8 * 8), dims=(8, 8, 8))})
    # isosurface: the volume, the colouring volume, the slice landmarks.
    c.add_variants("isosurface", "-i", scalar_image_variants(core=True))
    c.add_variants("isosurface", "--color-by", scalar_image_variants(core=True))
    slices = BASES["isosurface"] + ["--slices", "slices"]
    for ext in (".fcsv", ".pts"):
        for label, name, files, expect in single_set_variants(ext, core=True)[:None if ext == ".fcsv" else 2]:
            c.add("isosurface --landmarks %s %s" % (ext, label), slices + ["--landmarks", name],
                  (name,) if expect == REFUSED else expect, dict(files, slices=FOLDER))
    # texmap: the mesh, the constraints, the texture.
    c.add_variants("texmap", "--mesh", surface_variants(".off", SQUARE_POINTS, SQUARE_FACES, core=True))
    for ext in (".obj", ".ply", ".stl", ".vtp"):
        c.add_variants("texmap", "--mesh", nan_vertex(ext, SQUARE_POINTS, SQUARE_FACES))
    c.add_variants("texmap", "--constraints", uv_variants())
    c.add_variants("texmap", "--texture", png_variants(core=True))
    # deform2d: image, mesh, shape, and the constraints of an image and of a mesh.
    c.add_variants("deform2d", "--image", png_variants())
    c.add_variants("deform2d", "--constraints", xy_variants())
    mesh_base = drop_option(BASES["deform2d"], "--image") + ["--mesh", "sq.off"]
    mesh_base = set_option(set_option(mesh_base, "--constraints", "mesh-xy.csv"), "-o", "deformed.off")
    c.add_variants("deform2d", "--mesh", surface_variants(".off", SQUARE_POINTS, SQUARE_FACES, core=True), mesh_base)
    for ext in (".obj", ".ply", ".vtp"):
        c.add_variants("deform2d", "--mesh", nan_vertex(ext, SQUARE_POINTS, SQUARE_FACES), mesh_base)
    c.add("deform2d --mesh not planar", set_option(mesh_base, "--mesh", "cube.off"), ("cube.off",))
    c.add_variants("deform2d", "--constraints", xy_variants(MESH_XY, core=True)[1:], mesh_base, tag="mesh")
    shape_base = set_option(drop_option(BASES["deform2d"], "--image"), "--constraints", "shape-xy.csv")
    c.add_variants("deform2d", "--shape", png_variants(core=True), shape_base + ["--shape", "g.png"])
    c.add("deform2d --shape all background", shape_base + ["--shape", "black.png"], ("black.png",),
          {"black.png": png(rows=b"\0" * (65 * 64))})
    # magnify: the image and the frames.
    c.add_variants("magnify", "--image", png_variants(core=True))
    frames = drop_option(BASES["magnify"], "--image") + ["--frames", "frames/*.png"]
    frames = set_option(drop_option(frames, "-r"), "-o", "out-frames")
    c.add("magnify --frames valid", frames, ACCEPT, {"out-frames": FOLDER})
    c.add("magnify --frames none match", set_option(frames, "--frames", "none/*.png"), ("none/*.png",),
          {"out-frames": FOLDER})
    c.add("magnify --frames one is noise", frames, ("b.png",), {"out-frames": FOLDER, "frames/b.png": garbage()})
    c.add("magnify --frames one is cut", frames, ("b.png",), {"out-frames": FOLDER, "frames/b.png": png()[:70]})
    c.add("magnify --frames one has a bad CRC", frames, ("b.png",),
          {"out-frames": FOLDER, "frames/b.png": png_variants(core=True)[-1][2]["hostile.png"]})
    c.add("magnify --frames sizes differ", frames, ("b.png",), {"out-frames": FOLDER, "frames/b.png": png(48, 64)})
    c.add("magnify --frames a folder among them", frames, EITHER, {"out-frames": FOLDER, "frames/b.png": FOLDER})
    c.add("magnify --frames output folder missing", set_option(frames, "-o", "no-such"), ("no-such",))
    c.add("magnify --frames output is a file", set_option(frames, "-o", "file"), ("file",), {"file": "x"})
    c.add("magnify --frames output is the frames folder", set_option(frames, "-o", "frames") + ["-f"], ("frames",))
    c.add("magnify --frames existing frame, no --force", frames, ("a.png",),
          {"out-frames/a.png": b"precious", "out-frames": FOLDER})
    # smooth: the mesh in every format, in full; partition, skinslide: the mesh pair; tetwarp: every mesh input.
    for ext in (".off", ".obj", ".ply", ".stl", ".vtp"):
        c.add_variants("smooth", "--mesh", surface_variants(ext))
    for command in ("partition", "skinslide"):
        c.add_variants(command, "--before", surface_variants(".off", core=True))
        after = set_option(drop_option(BASES[command], "-l"), "--after", "after.off")
        c.add_variants(command, "--after", surface_variants(".off", core=True)[:3], after)
        c.add(command + " --after other vertex count", set_option(after, "--after", "sq.off"), ("sq.off",))
        c.add(command + " --write-after without -l", after + ["--write-after", "md.off"], ("--write-after",))
        c.add_variants(command, "-l", pair_variants(core=True, valid=CUBE_PAIRS)[:6])
    c.add_variants("tetwarp", "--mesh", surface_variants(".off", core=True))
    for ext in (".obj", ".ply", ".stl", ".vtp"):
        c.add_variants("tetwarp", "--mesh", nan_vertex(ext))
    c.add_variants("tetwarp", "--mesh", tet_mesh_variants())
    c.add("tetwarp two --mesh, one of them noise", BASES["tetwarp"] + ["inner.off"], ("inner.off",),
          {"inner.off": garbage()})
    c.add("tetwarp --mesh open surface", set_option(BASES["tetwarp"], "--mesh", "sq.off"), ("sq.off",))
    label_base = drop_option(BASES["tetwarp"], "--mesh") + ["--label-image", "ball.mha"]
    c.add_variants("tetwarp", "--label-image", scalar_image_variants(core=True), label_base)
    c.add("tetwarp --label absent from the image", label_base + ["--label", "7"], ("7",))
    c.add_variants("tetwarp", "-l", pair_variants(core=True, valid=CUBE_PAIRS)[:6])
    c.add("tetwarp -l 3 landmarks", BASES["tetwarp"], ("cube.csv",),
          {"cube.csv": PAIRS_HEADER + "-5,-5,-5,-5,-5,-5\n-2,0,0,2,0,0\n2,0,0,-2,0,0\n"})
    cube_fixed = [(-5, -5, -5), (5, 5, -5), (5, -5, 5), (-5, 5, 5), (0, 0, 0)]
    for ext in (".mrk.json",):
        base = landmark_set_base("tetwarp", "--fixed-landmarks", "--moving-landmarks", ext)
        c.add_variants("tetwarp", "--fixed-landmarks", single_set_variants(ext, cube_fixed, core=True), base)
        c.add_variants("tetwarp", "--moving-landmarks", single_set_variants(ext, cube_fixed, core=True)[1:2], base)
    # demo: its landmark pair table (2-D or 3-D).
    c.add_variants("demo", "-l", pair_variants(core=True))
    c.add("demo -l 2-D table", set_option(BASES["demo"], "-l", "2d.csv"), ACCEPT,
          {"2d.csv": "fixed_x,fixed_y,moving_x,moving_y\n0,0,0,0\n10,0,10,0\n0,10,0,10\n5,5,6,5\n"})


# Every number option: NaN, the infinities and 1e309 (NONFINITE), and the values outside its range. Where the help
# gives a range, its ends are probed; 0 only where it is invalid. An option that must be positive gets NaN, +inf and
# 1e309 (its negative side is probed by -1: a range check that lets -1 through would let -inf through too).
SIGNED = NONFINITE + ("-1e309",)


def positive(*extra):
    return ("nan", "inf", "1e309") + extra


NUMBERS = {
    "warp": [("--tolerance", SIGNED + ("-1", "0")), ("--safety-factor", positive("-1", "0", "1")),
             ("--max-iterations", ("nan", "1e309", "-1", "0", HUGE_INTEGER)),
             ("--max-distortion", ("nan", "-inf", "-1", "0", "0.5")),
             ("--default-value", SIGNED), ("--threads", ("nan", "-1", "0", HUGE_INTEGER)),
             ("--snapshot-threshold", NONFINITE)],
    "transform-points": [("--tolerance", positive("-inf", "-1", "0"))],
    "isosurface": [("--label", SIGNED), ("--smooth", ("nan", "-1", "1e309", HUGE_INTEGER))],
    "texmap": [("--tolerance", positive("-1", "0")), ("--max-iterations", ("nan", "-1", "0", HUGE_INTEGER))],
    "deform2d": [("--step", positive("-1", "0", "0.5")), ("--min-stretch", positive("-1", "0", "1.5")),
                 ("--max-stretch", positive("-1", "0.5")), ("--max-rotation", positive("-inf", "-1", "181")),
                 ("--tolerance", positive("-1", "0")), ("--max-iterations", ("nan", "-1", "0")),
                 ("--background", NONFINITE)],
    "magnify": [("--zoom", positive("-1", "0", "1", "0.5", "1e6")), ("--step", positive("0", "1"))],
    "partition": [("--stop-ratio", positive("-1", "0", "2")),
                  ("--min-region-faces", ("nan", "-1", "0", "1e309", HUGE_INTEGER)),
                  ("--band", positive("-inf", "-1", "1")),
                  ("--refinement-rings", ("nan", "-1", "0", HUGE_INTEGER))],
    "smooth": [("--iterations", ("nan", "-1", "1e309", HUGE_INTEGER)), ("--lambda", positive("-inf", "-1", "0"))],
    "skinslide": [("--smoothing-iterations", ("nan", "-1", "1e309", HUGE_INTEGER))],
    "tetwarp": [("--tolerance", positive("-1", "0")), ("--safety-factor", positive("0", "1")),
                ("--max-iterations", ("nan", "-1", "0")), ("--radius-edge-ratio", positive("-inf", "-1", "0.5", "1")),
                ("--min-dihedral-angle", positive("-1", "180")), ("--max-volume", positive("-inf", "-1")),
                ("--threads", ("nan", "0", "-1")), ("--smooth", ("nan", "-1"))],
    "demo": [("--grid-size", ("nan", "-1", "0", "1", "402")), ("--margin", positive("-inf", "-1")),
             ("--safety-factor", positive("0", "1")), ("--tolerance", positive("-1", "0")),
             ("--max-iterations", ("nan", "-1", "0", HUGE_INTEGER))],
}
# Messages that name a value by its meaning instead of the option's name (the option is still identified).
OPTION_WORDS = {("tetwarp", "--radius-edge-ratio"): "--radius-edge-ratio|radius-edge ratio",
                ("tetwarp", "--min-dihedral-angle"): "--min-dihedral-angle|dihedral angle"}


def add_number_cases(c):
    for command, options in NUMBERS.items():
        for option, values in options:
            for value in values:
                c.add("%s %s %s" % (command, option, value), set_option(BASES[command], option, value),
                      (OPTION_WORDS.get((command, option), option),))
    # Options that only count with another one: give that one too.
    with_alpha = BASES["deform2d"] + ["--bound", "alpha"]
    for option, values in (("--min-det", positive("-1", "0", "2")), ("--max-det", positive("-1", "0.5"))):
        for value in values:
            c.add("deform2d alpha %s %s" % (option, value), set_option(with_alpha, option, value), (option,))
    label_base = drop_option(BASES["tetwarp"], "--mesh") + ["--label-image", "ball.mha"]
    for value in NONFINITE:
        c.add("tetwarp --label %s" % value, set_option(label_base, "--label", value), ("--label",))
    threshold = drop_option(BASES["isosurface"], "--label")
    for value in ("nan", "-inf", "1e309"):
        c.add("isosurface --threshold %s" % value, set_option(threshold, "--threshold", value), ("--threshold",))
    colour = BASES["isosurface"] + ["--color-by", "detj.mha", "--slices", "s"]
    for value in ("nan:1", "0:nan", "-inf:1", "0:1e309", "2:1", "1", "a:b"):
        c.add("isosurface --range %s" % value, colour + ["--range", value], ("--range",), {"s": FOLDER})
    for value in ("nan", "-1", "0.3"):  # tangent smoothing needs lambda in (0, 0.25)
        c.add("smooth tangent --lambda %s" % value, BASES["smooth"] + ["--method", "tangent", "--lambda", value],
              ("--lambda",))
    for kind, option in (("gaussian", "--sigma"), ("wendland", "--support")):
        for value in positive("-inf", "-1", "0"):
            c.add("demo %s %s %s" % (kind, option, value), BASES["demo"] + ["-k", kind, option, value], (option,))
        c.add("demo %s without %s" % (kind, option), BASES["demo"] + ["-k", kind], (option,))
    # Kernels with a width, in every command that takes one.
    for command in ("warp", "texmap", "tetwarp"):
        for kind in ("gaussian", "wendland"):
            for value in positive("-1", "0", "x") if command == "warp" else ("nan", "-1"):
                c.add("%s -k %s:%s" % (command, kind, value), set_option(BASES[command], "-k", "%s:%s" % (kind, value)),
                      ("%s:%s" % (kind, value),))
        c.add("%s -k unknown" % command, set_option(BASES[command], "-k", "cubic"), ("cubic",))
    c.add("warp -k far too narrow", set_option(BASES["warp"], "-k", "gaussian:1e-300"), ("1e-300",))
    # Options with several numbers.
    for values in (("nan", "28", "8", "8"), ("28", "inf", "8", "8"), ("28", "28", "-8", "8"), ("28", "28", "0", "8"),
                   ("28", "28", "1e309", "8"), ("-5", "28", "8", "8"), ("60", "60", "8", "8")):
        c.add("magnify --roi %s" % " ".join(values), set_option(BASES["magnify"], "--roi", *values), ("--roi",))
    for values in (("nan", "0", "1"), ("inf", "0", "1"), ("0", "0", "0"), ("1e309", "0", "0")):
        c.add("texmap --view %s" % " ".join(values),
              BASES["texmap"] + ["--render", "render.png", "--view"] + list(values), ("--view",))
    for value in ("0x0", "-1x600", "nanx600", "1e309x600", "800", "800x", "100000x100000"):
        c.add("isosurface --size %s" % value, BASES["isosurface"] + ["--png", "picture.png", "--size", value],
              ("--size",))
    # Words where one of a list is expected.
    for command, option in (("warp", "-i"), ("warp", "--digital-diffeomorphism"),
                            ("transform-points", "--coordinate-system"), ("texmap", "--boundary"),
                            ("deform2d", "--bound"), ("deform2d", "--interpolation"), ("magnify", "--interpolation"),
                            ("magnify", "--field-interpolation"), ("smooth", "--method"), ("skinslide", "--method"),
                            ("skinslide", "--resample"), ("tetwarp", "--mesh-coordinates"), ("tetwarp", "--domain"),
                            ("demo", "-k")):
        c.add("%s %s bogus" % (command, option), set_option(BASES[command], option, "bogus"), ("bogus",))
    # --camera is only read with --png, which needs a display the probe does not have.
    for command in ("isosurface", "partition", "skinslide"):
        c.add("%s --camera bogus, no --png" % command, BASES[command] + ["--camera", "bogus"], EITHER)


def add_output_cases(c):
    """Every writer: a folder, a missing folder, an unknown extension, an existing file without --force, a read-only
    folder, an input (even with --force), another output."""
    for command, outputs in OUTPUTS.items():
        inputs = [a for a in BASES[command][1:] if a in c.inputs]
        for option, name in outputs.items():
            base = BASES[command] + OUTPUT_NEEDS.get((command, option), [])
            stem, ext = split_ext(name)
            at = lambda path: set_option(base, option, path)
            c.add("%s %s is a folder" % (command, option), at(name) + ["-f"], (name, "folder"), {name: FOLDER})
            c.add("%s %s folder missing" % (command, option), at("no/such/" + name), ("no/such",))
            c.add("%s %s exists, no --force" % (command, option), at(name), (name, "--force"), {name: b"precious"})
            c.add("%s %s read-only folder" % (command, option), at("locked/" + name), ("locked/" + name,),
                  {"locked": READ_ONLY_FOLDER}, as_other_user=True, forbid=WRONG_REASON)
            if option in TYPED_OUTPUTS:
                c.add("%s %s unknown extension" % (command, option), at(stem + ".xyz"), (stem + ".xyz",))
        # The first output is each input in turn (the report takes any name, so it stands in for the others), also
        # spelt ./input, by its absolute path and through a link.
        first = list(outputs)[0]
        for source in inputs:
            option = first if split_ext(source)[1] == split_ext(outputs[first])[1] or "-r" not in outputs else "-r"
            c.add("%s %s is input %s" % (command, option, source), set_option(BASES[command], option, source) + ["-f"],
                  (source,))
        if command in ALIAS_CHECKS:
            source = inputs[0]
            link = "link" + split_ext(source)[1]
            for label, path, shown, files in (("./input", "./" + source, source, {}),
                                              ("the input by absolute path", "{case}/" + source, source, {}),
                                              ("a link to the input", link, link, {link: ("link", source)})):
                c.add("%s %s is %s" % (command, first, label), set_option(BASES[command], first, path) + ["-f"],
                      (shown,), files)
        # Two outputs, one path.
        names = list(outputs.items())
        for (one, name), (other, _) in zip(names, names[1:]):
            base = BASES[command] + OUTPUT_NEEDS.get((command, one), []) + OUTPUT_NEEDS.get((command, other), [])
            c.add("%s %s and %s one path" % (command, one, other),
                  set_option(set_option(base, one, name), other, name) + ["-f"], (name,))
    for command, option in RENDERING_OUTPUTS.items():
        c.add("%s %s is an input" % (command, option), set_option(BASES[command], option, "g.png") + ["-f"], ("g.png",),
              {"g.png": png()})
        c.add("%s %s is a folder" % (command, option), set_option(BASES[command], option, "p.png") + ["-f"],
              ("p.png",), {"p.png": FOLDER})
    # texmap's .mtl sits beside the OBJ: an existing one is an existing output; and it must not replace an input.
    c.add("texmap existing .mtl, no --force", BASES["texmap"] + ["--texture", "g.png"], ("tex.mtl",),
          {"tex.mtl": "newmtl precious\n"})
    c.add("texmap .mtl is the texture", BASES["texmap"] + ["--texture", "tex.mtl", "-f"], ("tex.mtl",),
          {"tex.mtl": png()})
    # .vdb outputs of a sparse warp.
    for option in ("-o", "-d", "-j"):
        c.add("warp %s .vdb is a folder" % option,
              set_option(set_option(BASES["warp"], "-m", "moving.vdb"), option, "x.vdb") + ["-f"], ("x.vdb", "folder"),
              {"x.vdb": FOLDER})
    # Folders of pictures.
    c.add("warp --snapshots folder missing", BASES["warp"] + ["--snapshots", "no-such"], ("--snapshots",))
    c.add("isosurface --slices folder missing", BASES["isosurface"] + ["--slices", "no-such"], ("no-such",))
    c.add("isosurface --slices is a file", BASES["isosurface"] + ["--slices", "ball.mha"], ("ball.mha",))
    c.add("isosurface --slices existing picture, no --force", BASES["isosurface"] + ["--slices", "s"],
          ("slice-axial.png",), {"s": FOLDER, "s/slice-axial.png": b"precious"})
    c.add("isosurface --slices read-only folder", BASES["isosurface"] + ["--slices", "locked"], ("locked",),
          {"locked": READ_ONLY_FOLDER}, as_other_user=True, forbid=WRONG_REASON)


def add_baseline_and_loop_cases(c):
    """Valid runs (so that every refusal above is a refusal of the hostile part), and loops that must end."""
    for command, args in BASES.items():
        c.add("%s baseline" % command, args, ACCEPT)
    for image in ("moving.nii", "moving.nii.gz", "moving.nrrd", "moving.vdb"):
        c.add("warp baseline %s" % image, set_option(BASES["warp"], "-m", image), ACCEPT)
    c.add("warp baseline every output", BASES["warp"] + ["-d", "f.nii.gz", "--inverse-displacement-field",
                                                         "i.nii.gz", "-j", "j.nii.gz", "-t", "t-out.json",
                                                         "--reference", "reference.mha"], ACCEPT)
    c.add("warp baseline .vdb outputs", set_option(BASES["warp"], "-o", "o.vdb") + ["-j", "j.vdb"], ACCEPT)
    c.add("warp baseline .vdb grid, every output", set_option(set_option(BASES["warp"], "-m", "moving.vdb"), "-o",
                                                              "o.vdb") + ["-d", "d.vdb", "-j", "j.vdb"], ACCEPT)
    for ext in (".fcsv", ".mrk.json", ".csv", ".txt", ".pts"):
        c.add("warp baseline %s landmarks" % ext, landmark_set_base("warp", "--fixed-landmarks", "--moving-landmarks",
                                                                    ext), ACCEPT)
        c.add("transform-points baseline to %s" % ext, set_option(BASES["transform-points"], "-o", "mapped" + ext),
              ACCEPT)
    c.add("transform-points baseline --inverse", BASES["transform-points"] + ["--inverse"], ACCEPT)
    c.add("transform-points baseline ANTs point columns", set_option(BASES["transform-points"], "-p", "ants.txt"),
          ACCEPT, {"ants.txt": "x,y,z,t,label,mass,volume,count\n1,2,3,0,1,1,1,1\n-9,0,0,0,2,1,1,1\n"})
    c.add("jacobian baseline every output", BASES["jacobian"] + ["--digital-image", "d.nii.gz", "-m", "mask.mha"],
          ACCEPT)
    for ext in (".stl", ".ply", ".obj", ".off"):
        c.add("isosurface baseline %s" % ext, set_option(BASES["isosurface"], "-o", "surface" + ext), ACCEPT)
    c.add("isosurface baseline --threshold", set_option(drop_option(BASES["isosurface"], "--label"), "--threshold",
                                                        "0.5"), ACCEPT)
    c.add("isosurface baseline slices", BASES["isosurface"] + ["--slices", "s", "--landmarks", "fixed.fcsv",
                                                               "--color-by", "detj.mha", "--range", "0:2"],
          ACCEPT, {"s": FOLDER})
    c.add("texmap baseline picture and texture", BASES["texmap"] + ["--png", "p.png", "--texture", "g.png"], ACCEPT)
    c.add("deform2d baseline mesh", set_option(set_option(drop_option(BASES["deform2d"], "--image"), "--constraints",
                                                          "mesh-xy.csv"), "-o", "d.off") + ["--mesh", "sq.off"],
          ACCEPT)
    c.add("deform2d baseline shape", set_option(drop_option(BASES["deform2d"], "--image"), "--constraints",
                                                "shape-xy.csv") + ["--shape", "g.png", "--png", "p.png"], ACCEPT)
    c.add("magnify baseline picture", BASES["magnify"] + ["--png", "p.png"], ACCEPT)
    for command in ("partition", "skinslide"):
        c.add("%s baseline --write-after" % command, BASES[command] + ["--write-after", "md.off"], ACCEPT)
        c.add("%s baseline --after" % command, set_option(drop_option(BASES[command], "-l"), "--after", "after.off"),
              ACCEPT)
    c.add("tetwarp baseline every output", BASES["tetwarp"] + ["--surfaces", "s.vtp", "--tetrahedralization",
                                                               "t.vtu", "--compare-one-shot", "--one-shot-output",
                                                               "o.vtu"], ACCEPT)
    c.add("tetwarp baseline --label-image", drop_option(BASES["tetwarp"], "--mesh") + ["--label-image", "ball.mha"],
          ACCEPT)
    # Loops bounded by the options: each must end (any exit status), well within the time-out.
    crossing = PAIRS_HEADER + CORNERS + "-3,0,0,3,0,0\n3,0,0,-3,0,0\n"
    cube_crossing = CUBE_PAIRS.replace("0,0,0,1,0.5,0\n", "-2,0,0,2,0,0\n2,0,0,-2,0,0\n")
    c.add("warp tolerance longer than the legs", BASES["warp"] + ["--tolerance", "1e6", "--max-iterations", "3"],
          EITHER, {"pairs.csv": crossing})
    # (warp stalls after some 18 iterations here, each slower than the last: a few keep the probe quick)
    c.add("warp crossing, no reroute", BASES["warp"] + ["--no-reroute", "--max-iterations", "5"], EITHER,
          {"pairs.csv": crossing})
    c.add("demo crossing, no reroute, many iterations", BASES["demo"] + ["--no-reroute", "--max-iterations", "100000"],
          EITHER, {"pairs.csv": crossing})
    c.add("tetwarp crossing, no reroute", BASES["tetwarp"] + ["--no-reroute", "--max-iterations", "100000"], EITHER,
          {"cube.csv": cube_crossing})
    c.add("tetwarp --max-volume tiny", BASES["tetwarp"] + ["--max-volume", "1e-300"], ("1e-300",))
    c.add("tetwarp --min-dihedral-angle 25", BASES["tetwarp"] + ["--min-dihedral-angle", "25"], EITHER)
    c.add("tetwarp --radius-edge-ratio 1.1", BASES["tetwarp"] + ["--radius-edge-ratio", "1.1", "--max-volume", "0.5"],
          EITHER)
    c.add("texmap far target, many iterations", set_option(BASES["texmap"], "--constraints", "far.csv") +
          ["--max-iterations", "100000"], EITHER, {"far.csv": "vertex,u,v\n4,0.99,0.99\n"})
    c.add("deform2d unreachable targets", BASES["deform2d"] + ["--max-iterations", "100000"], EITHER,
          {"xy.csv": IMAGE_XY + "33,32,31,32\n"})
    c.add("smooth many iterations", BASES["smooth"] + ["--iterations", "100000"], EITHER)
    c.add("smooth curvature flow many steps", BASES["smooth"] + ["--method", "curvature-flow", "--iterations",
                                                                 "100000"], EITHER)
    c.add("skinslide many sweeps", BASES["skinslide"] + ["--smoothing-iterations", "100000"], EITHER)
    c.add("isosurface many smoothing iterations", BASES["isosurface"] + ["--smooth", "20000"], EITHER)
    c.add("isosurface label absent", set_option(BASES["isosurface"], "--label", "1e30"), EITHER)
    c.add("magnify --step 2", set_option(BASES["magnify"], "--step", "2"), EITHER)


def cases(vdb):
    c = CaseList(base_files(vdb))
    add_baseline_and_loop_cases(c)
    add_input_cases(c, vdb)
    add_number_cases(c)
    add_output_cases(c)
    names = [case.name for case in c.cases]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    assert not duplicates, "duplicate case names: %s" % duplicates
    return c.cases


# ----------------------------------------------------------------------------------------------------------------
# Running a case and judging it from outside.
# ----------------------------------------------------------------------------------------------------------------

def make_files(folder, files):
    for path, content in files.items():
        full = os.path.join(folder, path)
        os.makedirs(os.path.dirname(full), exist_ok=True)
        if content in (FOLDER, READ_ONLY_FOLDER):
            os.makedirs(full, exist_ok=True)
        elif isinstance(content, tuple):
            os.symlink(content[1], full)
        else:
            with open(full, "wb") as f:
                f.write(content if isinstance(content, bytes) else content.encode())
    for path, content in files.items():  # last, so nothing above needs to write in them
        if content == READ_ONLY_FOLDER:
            os.chmod(os.path.join(folder, path), 0o555)


def snapshot(folder):
    """Every entry under `folder` with its content's hash, so a refused run can be shown to have changed nothing."""
    state = {}
    for root, dirs, names in os.walk(folder):
        for name in dirs + names:
            full = os.path.join(root, name)
            rel = os.path.relpath(full, folder)
            if os.path.islink(full):
                state[rel] = "link " + os.readlink(full)
            elif os.path.isdir(full):
                state[rel] = "folder"
            else:
                with open(full, "rb") as f:
                    state[rel] = hashlib.sha256(f.read()).hexdigest()
    return state


def finite_floats(blob, offset, count):
    values = struct.unpack_from("<%df" % count, blob, offset)
    return all(math.isfinite(v) for v in values)


def output_problem(path):
    """Why an output file written by a run that exited 0 is broken, or None."""
    with open(path, "rb") as f:
        blob = f.read()
    if not blob:
        return "empty"
    name = path.lower()
    if name.endswith(".json"):
        def no_constant(token):
            raise ValueError("non-finite number " + token)
        try:
            json.loads(blob.decode("utf-8-sig"), parse_constant=no_constant)
        except ValueError as error:
            return "not valid JSON (%s)" % str(error)[:80]
    elif name.endswith((".csv", ".txt", ".pts", ".fcsv", ".off", ".obj", ".mtl")) or (
            name.endswith((".stl", ".ply")) and blob[:5] in (b"solid", b"ply\nf")):
        if re.search(rb"(?i)(?<![a-z])(nan|inf|infinity)(?![a-z])", blob):
            return "a NaN or infinity in the text"
    elif name.endswith(".png"):
        if not blob.startswith(b"\x89PNG\r\n\x1a\n") or b"IEND" not in blob[-12:]:
            return "not a complete PNG"
    elif name.endswith((".nii", ".nii.gz")):
        try:
            blob = gzip.decompress(blob) if name.endswith(".gz") else blob
        except (OSError, EOFError) as error:
            return "broken gzip (%s)" % error
        dims = struct.unpack_from("<8h", blob, 40)
        datatype, bitpix = struct.unpack_from("<hh", blob, 70)
        offset = int(struct.unpack_from("<f", blob, 108)[0])
        count = 1
        for d in dims[1:dims[0] + 1]:
            count *= max(d, 1)
        if len(blob) < offset + count * bitpix // 8:
            return "NIfTI data shorter than its header says"
        if datatype == 16 and not finite_floats(blob, offset, count):
            return "a NaN or infinite voxel"
    elif name.endswith((".vtp", ".vtu")):
        if not blob.rstrip().endswith(b"</VTKFile>"):
            return "VTK XML file not complete"
    elif name.endswith(".vdb"):
        if not blob.startswith(b" BDV"):
            return "not an OpenVDB file"
    return None


MESSAGE_LIMIT = 64 * 1024  # standard error kept per case; more is itself a problem (and must not fill the memory)


def run_limited(args, folder, demote):
    """Runs args in folder; returns (exit status or "timeout", the first MESSAGE_LIMIT bytes of standard error as
    text, the size of all of it)."""
    process = subprocess.Popen(args, cwd=folder, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, preexec_fn=demote)
    kept, size = [], [0]

    def drain():  # read all of standard error, keep its start
        while True:
            chunk = process.stderr.read(65536)
            if not chunk:
                return
            if size[0] < MESSAGE_LIMIT:
                kept.append(chunk[:MESSAGE_LIMIT - size[0]])
            size[0] += len(chunk)

    reader = threading.Thread(target=drain)
    reader.start()
    try:
        status = process.wait(timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()
        status = "timeout"
    reader.join()
    process.stderr.close()
    return status, b"".join(kept).decode(errors="replace"), size[0]


def as_nobody():
    os.setgid(65534)
    os.setuid(65534)


def can_run_as_nobody(binary, work):
    """Whether user nobody can run the binary in the work folder (the read-only cases need that when run as root)."""
    try:
        return subprocess.run([binary, "--version"], cwd=work, capture_output=True, preexec_fn=as_nobody,
                              timeout=TIMEOUT).returncode == 0
    except (OSError, subprocess.SubprocessError):
        return False


def run_case(binary, work, number, case):
    """Runs one case in its own folder; returns (case, problems, standard error, exit status, seconds)."""
    folder = os.path.join(work, "case-%04d" % number)
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    make_files(folder, case.files)
    before = snapshot(folder)
    args = [binary] + [a.replace("{case}", folder) for a in case.args]
    demote = None
    if case.as_other_user and os.geteuid() == 0:
        # root writes into read-only folders: run as nobody, who can read the inputs but not write in them.
        demote = as_nobody
        os.chmod(folder, 0o777)  # nobody writes the other outputs here, but not in the read-only folder
    for attempt in range(60):
        started = time.time()
        try:
            status, err, size = run_limited(args, folder, demote)
        except (OSError, subprocess.SubprocessError):
            # The binary is being rebuilt (missing, not yet executable, or busy): wait for it.
            time.sleep(1)
            continue
        if status == 127 and "error while loading shared libraries" in err:  # so are its libraries
            time.sleep(1)
            continue
        break
    else:
        raise SystemExit("cannot run %s" % binary)
    seconds = time.time() - started
    after = snapshot(folder)
    problems = judge(case, status, err, before, after, folder)
    if size > MESSAGE_LIMIT:
        problems.append("a message of %d bytes" % size)
    for path, content in case.files.items():  # let the clean-up remove what is inside
        if content == READ_ONLY_FOLDER:
            os.chmod(os.path.join(folder, path), 0o755)
    shutil.rmtree(folder, ignore_errors=True)
    return case, problems, err, status, seconds


def judge(case, status, err, before, after, folder):
    problems = []
    refused = isinstance(case.expect, tuple)
    if status == "timeout":
        problems.append("no answer within %d s" % TIMEOUT)
    elif status < 0 or status > 2:
        problems.append("exit status %s" % status)
    elif refused and status == 0:
        problems.append("exit 0")
    elif case.expect == ACCEPT and status != 0:
        problems.append("refused (exit %d) a valid input" % status)
    if refused and status not in (0, "timeout"):
        # "a|b": either will do
        missing = [text for text in case.expect if not any(t in err for t in text.split("|"))]
        if missing:
            problems.append("message lacks %s" % ", ".join("'%s'" % m for m in missing))
    for label, pattern in (("a memory address", ADDRESS), ("a 40-digit number", LONG_NUMBER),
                           ("an internal name", INTERNAL)):
        found = pattern.search(err)
        if found:
            problems.append("message shows %s: '%s'" % (label, found.group(0)[:50]))
    # A folder that is the culprit must be called a folder, not a missing file.
    if case.forbid and status not in (0, "timeout") and re.search(case.forbid, err):
        problems.append("message says '%s'" % re.search(case.forbid, err).group(0))
    folders = [p for p, content in case.files.items() if content == FOLDER and p in case.args]
    named = lambda p, text: re.search(r"(?<![\w.-])%s(?![\w.-])" % re.escape(p), text)
    if refused and status not in (0, "timeout") and any(named(p, text) for p in folders for text in case.expect):
        if re.search(r"(?i)no such file|missing", err):
            problems.append("a folder reported as a missing file")
        elif not re.search(r"(?i)folder|directory|not a (?:regular )?file", err):
            problems.append("a folder not called a folder")
    hidden = [p for p in after if os.path.basename(p).startswith(".foldfree") or ".tmp-" in p]
    if hidden:
        problems.append("temporary files left: %s" % hidden)
    if refused or (status not in (0, "timeout") and case.expect == ACCEPT):
        changed = sorted(p for p in set(before) | set(after) if before.get(p) != after.get(p))
        if changed:
            problems.append("files changed: %s" % changed)
    if status == 0:
        written = sorted(p for p in after if after[p] != before.get(p) and after[p] != "folder")
        for path in written:
            problem = output_problem(os.path.join(folder, path))
            if problem:
                problems.append("exit 0 but output %s is broken: %s" % (path, problem))
        outputs = OUTPUTS.get(case.args[0], {})
        for option, value in zip(case.args, case.args[1:]):
            if option in outputs and not os.path.exists(os.path.join(folder, value.replace("{case}", folder))):
                problems.append("exit 0 but no %s file %s" % (option, value))
    return problems


def seed_vdb(binary, work):
    """A valid OpenVDB file, written by foldfree itself (the format is too rich to write here)."""
    folder = os.path.join(work, "seed")
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    make_files(folder, {"moving.mha": meta_image(), "pairs.csv": PAIRS})
    run = subprocess.run([binary, "warp", "-m", "moving.mha", "-l", "pairs.csv", "-o", "seed.vdb", "-q"], cwd=folder,
                         capture_output=True, timeout=TIMEOUT)
    path = os.path.join(folder, "seed.vdb")
    if run.returncode != 0 or not os.path.exists(path):
        sys.exit("cannot make the .vdb seed: %s" % run.stderr.decode(errors="replace"))
    with open(path, "rb") as f:
        blob = f.read()
    shutil.rmtree(folder, ignore_errors=True)
    return blob


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    binary = os.path.abspath(sys.argv[1])
    work = os.path.abspath(sys.argv[2])
    only = sys.argv[4] if len(sys.argv) > 4 and sys.argv[3] == "--only" else None
    os.makedirs(work, exist_ok=True)
    os.chmod(work, 0o755)  # a demoted run must reach its case folder
    started = time.time()
    selected = [case for case in cases(seed_vdb(binary, work)) if not only or only in case.name]
    if os.geteuid() == 0 and not can_run_as_nobody(binary, work):
        skipped = [case for case in selected if case.as_other_user]
        print("skipped %d read-only-folder cases: root ignores permissions, and user nobody cannot run %s in %s"
              % (len(skipped), binary, work))
        selected = [case for case in selected if not case.as_other_user]
    failures, durations = [], []
    with ThreadPoolExecutor(WORKERS) as pool:
        results = pool.map(lambda item: run_case(binary, work, *item), enumerate(selected))
        for case, problems, err, status, seconds in results:
            durations.append((seconds, case.name))
            verdict = "ok" + (" (exit %s)" % status if case.expect == EITHER else "")
            line = "%-62s %s" % (case.name, verdict if not problems else "FAIL: " + "; ".join(problems))
            if problems:
                line += "\n    $ foldfree %s\n    exit %s, %.1f s\n    %s" % (
                    " ".join(case.args), status, seconds, err.strip().replace("\n", "\n    ")[:800])
                failures.append(case.name)
            print(line, flush=True)
    slowest = sorted(durations, reverse=True)[:5]
    print("slowest: " + ", ".join("%s %.1f s" % (name, seconds) for seconds, name in slowest))
    print("%d cases tried, %d behaved, %d did not (%.0f s)" % (len(selected), len(selected) - len(failures),
                                                               len(failures), time.time() - started))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
