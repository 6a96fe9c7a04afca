#!/usr/bin/env python3
"""Hostile-input probe of every foldfree subcommand (issue 17).

Each case runs the `foldfree` binary on a bad input or option in a fresh folder and checks, from outside the
process, what any user would: the exit status is 1 or 2 (not 0, not a signal, not a time-out), standard error
names the culprit, and the folder holds afterwards exactly the files it held before (no output, no hidden
temporary file). Usage: hostile_input_probe.py FOLDFREE_BINARY WORK_FOLDER [--only SUBSTRING]
Exit status: 0 when every case behaved, 1 otherwise (the failing cases are listed)."""
import gzip
import os
import zlib
import shutil
import struct
import subprocess
import sys

TIMEOUT = 120


def write(path, data):
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(path, mode) as f:
        f.write(data)
    return path


def meta_image(path, size=(24, 24, 24), element="MET_UCHAR", data=None, dims=None):
    """A MetaImage .mha with LOCAL data; `dims` overrides the declared DimSize (a lying header)."""
    count = size[0] * size[1] * size[2]
    if data is None:
        data = bytes((x * 7) % 251 for x in range(count))
    header = (
        "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
        "TransformMatrix = 1 0 0 0 1 0 0 0 1\nOffset = -12 -12 -12\nElementSpacing = 1 1 1\n"
        "DimSize = %s\nElementType = %s\nElementDataFile = LOCAL\n" % (" ".join(map(str, dims or size)), element)
    )
    return write(path, header.encode() + data)


def nifti(path, size=(24, 24, 24), datatype=2, bitpix=8, data=None, vector=False, truncate=None):
    """A NIfTI-1 single file (.nii or .nii.gz): uint8 scalars, or float32 3-vectors (5-D, ITK's field layout)."""
    dims = [5 if vector else 3, size[0], size[1], size[2], 1, 3 if vector else 1, 1, 1]
    count = size[0] * size[1] * size[2] * (3 if vector else 1)
    if data is None:
        data = bytes(count * bitpix // 8)
    header = bytearray(352)
    struct.pack_into("<i", header, 0, 348)
    struct.pack_into("<8h", header, 40, *dims)
    struct.pack_into("<h", header, 68, 1007 if vector else 0)  # intent: vector
    struct.pack_into("<hh", header, 70, datatype, bitpix)
    struct.pack_into("<8f", header, 76, 1, 1, 1, 1, 1, 1, 1, 1)
    struct.pack_into("<f", header, 108, 352.0)
    struct.pack_into("<f", header, 112, 1.0)  # scl_slope
    struct.pack_into("<hh", header, 252, 0, 1)  # qform 0, sform scanner
    for row, values in enumerate(((-1, 0, 0, 12), (0, -1, 0, 12), (0, 0, 1, -12))):
        struct.pack_into("<4f", header, 280 + 16 * row, *values)
    header[344:348] = b"n+1\0"
    blob = bytes(header) + data
    if truncate is not None:
        blob = blob[: int(len(blob) * truncate)]
    if path.endswith(".gz"):
        blob = gzip.compress(blob)
        if truncate is not None:
            blob = blob[: int(len(blob) * 0.9)]
    return write(path, blob)


def png(path, width=16, height=16):
    """A valid 8-bit grey PNG."""
    rows = b"".join(b"\0" + bytes((x * 16 + y) % 256 for x in range(width)) for y in range(height))
    chunk = lambda kind, data: struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    blob = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0))
    blob += chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b"")
    return write(path, blob)


PAIRS = "fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z\n"
CORNERS = "-9,-9,-9,-9,-9,-9\n9,9,-9,9,9,-9\n9,-9,9,9,-9,9\n-9,9,9,-9,9,9\n"
GOOD_PAIRS = PAIRS + CORNERS + "0,0,0,2,1,0\n"
OFF_TETRA = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
CUBE_OFF = (
    "OFF\n8 12 0\n-5 -5 -5\n5 -5 -5\n5 5 -5\n-5 5 -5\n-5 -5 5\n5 -5 5\n5 5 5\n-5 5 5\n"
    "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n"
)
CUBE_PAIRS = PAIRS + "-5,-5,-5,-5,-5,-5\n5,5,-5,5,5,-5\n5,-5,5,5,-5,5\n-5,5,5,-5,5,5\n0,0,0,1,0.5,0\n"


def cases(folder):
    """(name, arguments, expected text in standard error or None, files to create first)."""
    p = lambda name: os.path.join(folder, name)
    image = lambda: meta_image(p("moving.mha"))
    pairs = lambda text=GOOD_PAIRS, name="pairs.csv": write(p(name), text)
    out = p("out.nii.gz")
    warp = lambda *extra: ["warp", "-m", p("moving.mha"), "-l", p("pairs.csv"), "-o", out, "-q"] + list(extra)
    c = []
    add = lambda name, args, expect, setup: c.append((name, args, expect, setup))

    # warp: images
    add("warp moving missing", warp(), "moving.mha", [pairs])
    add("warp moving is a folder", warp(), "folder", [pairs, lambda: os.mkdir(p("moving.mha"))])
    add("warp moving empty", warp(), "moving.mha", [pairs, lambda: write(p("moving.mha"), "")])
    add("warp moving garbage", warp(), "moving.mha", [pairs, lambda: write(p("moving.mha"), os.urandom(4096))])
    add("warp moving lies about its size", warp(), "moving.mha",
        [pairs, lambda: meta_image(p("moving.mha"), dims=(100000, 100000, 100000))])
    add("warp moving truncated .mha", warp(), "moving.mha",
        [pairs, lambda: write(p("moving.mha"), open(meta_image(p("moving.mha")), "rb").read()[:9000])])
    for suffix in (".nii", ".nii.gz"):
        name = "moving" + suffix
        add("warp moving truncated " + suffix,
            ["warp", "-m", p(name), "-l", p("pairs.csv"), "-o", out, "-q"], name,
            [pairs, lambda name=name: nifti(p(name), truncate=0.5)])
    nan_data = struct.pack("<%df" % (24 * 24 * 24), *([float("nan")] * (24 * 24 * 24)))
    add("warp moving NaN float .nii", ["warp", "-m", p("nan.nii"), "-l", p("pairs.csv"), "-o", out, "-q"],
        "nan.nii", [pairs, lambda: nifti(p("nan.nii"), datatype=16, bitpix=32, data=nan_data)])
    # warp: landmarks
    add("warp landmarks missing", warp(), "pairs.csv", [image])
    add("warp landmarks empty", warp(), "pairs.csv", [image, lambda: pairs("")])
    add("warp landmarks header only", warp(), "pairs.csv", [image, lambda: pairs(PAIRS)])
    add("warp landmarks binary", warp(), "pairs.csv", [image, lambda: write(p("pairs.csv"), os.urandom(2000))])
    add("warp landmarks text in a number", warp(), "pairs.csv", [image, lambda: pairs(PAIRS + CORNERS + "0,0,x,1,1,1\n")])
    add("warp landmarks 1e999", warp(), "pairs.csv", [image, lambda: pairs(PAIRS + CORNERS + "0,0,1e999,1,1,1\n")])
    add("warp landmarks short row", warp(), "pairs.csv", [image, lambda: pairs(PAIRS + CORNERS + "0,0,0,1\n")])
    add("warp landmarks coincident", warp(), "pairs.csv", [image, lambda: pairs(PAIRS + CORNERS + "0,0,0,1,1,1\n0,0,0,2,2,2\n")])
    add("warp landmarks outside", warp(), "pairs.csv", [image, lambda: pairs(PAIRS + CORNERS + "0,0,0,500,1,1\n")])
    add("warp landmarks coplanar", warp(), "pairs.csv",
        [image, lambda: pairs(PAIRS + "0,0,0,1,0,0\n5,0,0,5,1,0\n0,5,0,0,5,1\n5,5,0,5,5,0\n")])
    add("warp landmark folder", warp(), "pairs.csv", [image, lambda: os.mkdir(p("pairs.csv"))])
    add("warp fcsv garbage", ["warp", "-m", p("moving.mha"), "--fixed-landmarks", p("f.fcsv"), "--moving-landmarks",
                              p("m.fcsv"), "-o", out, "-q"], "f.fcsv",
        [image, lambda: write(p("f.fcsv"), "# Markups\nnonsense,1,2\n"), lambda: write(p("m.fcsv"), "x")])
    add("warp mrk.json malformed", ["warp", "-m", p("moving.mha"), "--fixed-landmarks", p("f.mrk.json"),
                                    "--moving-landmarks", p("m.mrk.json"), "-o", out, "-q"], "f.mrk.json",
        [image, lambda: write(p("f.mrk.json"), '{"markups": [{"controlPoints": [{"position": [1, 2]}'),
         lambda: write(p("m.mrk.json"), "{}")])
    add("warp mrk.json deep nesting", ["warp", "-m", p("moving.mha"), "--fixed-landmarks", p("f.mrk.json"),
                                       "--moving-landmarks", p("m.mrk.json"), "-o", out, "-q"], "mrk.json",
        [image, lambda: write(p("f.mrk.json"), "[" * 100000 + "]" * 100000), lambda: write(p("m.mrk.json"), "{}")])
    add("warp pts count mismatch", ["warp", "-m", p("moving.mha"), "--fixed-landmarks", p("f.pts"),
                                    "--moving-landmarks", p("m.pts"), "-o", out, "-q"], "f.pts",
        [image, lambda: write(p("f.pts"), "point\n5\n1 2 3\n"), lambda: write(p("m.pts"), "point\n1\n1 2 3\n")])
    # warp: options and outputs
    for option, value in (("--tolerance", "nan"), ("--tolerance", "-1"), ("--safety-factor", "inf"),
                          ("--max-iterations", "0"), ("--threads", "0"), ("--kernel", "gaussian:nan"),
                          ("--kernel", "gaussian:-1"), ("--kernel", "wendland:0"),
                          ("--max-distortion", "nan"), ("--default-value", "nan"), ("--interpolation", "cubic")):
        add("warp %s %s" % (option, value), warp(option, value), option.split(":")[0] if "kernel" not in option else "--kernel",
            [image, pairs])
    add("warp kernel far too narrow", warp("--kernel", "gaussian:1e-300"), "sigma", [image, pairs])
    add("warp output folder missing", ["warp", "-m", p("moving.mha"), "-l", p("pairs.csv"), "-o",
                                       p("no/such/out.nii.gz"), "-q"], "no/such", [image, pairs])
    add("warp output is a folder", ["warp", "-m", p("moving.mha"), "-l", p("pairs.csv"), "-o", p("dir.nii.gz"), "-q", "-f"],
        "dir.nii.gz", [image, pairs, lambda: os.mkdir(p("dir.nii.gz"))])
    add("warp output unknown extension", ["warp", "-m", p("moving.mha"), "-l", p("pairs.csv"), "-o", p("out.xyz"), "-q"],
        "out.xyz", [image, pairs])
    add("warp report is the landmarks", warp("-r", p("pairs.csv"), "-f"), "pairs.csv", [image, pairs])
    add("warp output is the moving image", ["warp", "-m", p("moving.mha"), "-l", p("pairs.csv"), "-o", p("moving.mha"),
                                            "-q", "-f"], "moving.mha", [image, pairs])
    add("warp two outputs one path", warp("-d", out), "out.nii.gz", [image, pairs])
    add("warp tolerance longer than the legs", warp("--tolerance", "1e6", "--max-iterations", "3", "-r", p("r.json")),
        None, [image, lambda: pairs(PAIRS + CORNERS + "-3,0,0,3,0,0\n3,0,0,-3,0,0\n")])

    # jacobian
    add("jacobian field missing", ["jacobian", "-i", p("field.nii.gz"), "-q"], "field.nii.gz", [])
    add("jacobian scalar image", ["jacobian", "-i", p("moving.mha"), "-q"], "moving.mha", [image])
    add("jacobian field truncated", ["jacobian", "-i", p("field.nii"), "-q"], "field.nii",
        [lambda: nifti(p("field.nii"), datatype=16, bitpix=32, vector=True, truncate=0.6)])
    nan_field = struct.pack("<%df" % (3 * 24 ** 3), *([float("nan")] * (3 * 24 ** 3)))
    add("jacobian field NaN .nii.gz", ["jacobian", "-i", p("field.nii.gz"), "-q"], "field.nii.gz",
        [lambda: nifti(p("field.nii.gz"), datatype=16, bitpix=32, vector=True, data=nan_field)])
    add("jacobian field lies about its size", ["jacobian", "-i", p("field.mha"), "-q"], "field.mha",
        [lambda: meta_image(p("field.mha"), element="MET_FLOAT", dims=(3000000, 3000000, 3000000))])

    # transform-points
    tp = ["transform-points", "-t", p("t.json"), "-p", p("points.csv"), "-o", p("mapped.csv"), "-q"]
    points = lambda: write(p("points.csv"), "x,y,z\n1,2,3\n")
    add("transform-points garbage json", tp, "t.json", [points, lambda: write(p("t.json"), "{not json")])
    add("transform-points wrong types", tp, "t.json",
        [points, lambda: write(p("t.json"), '{"format": "foldfree-composite-map", "steps": "many"}')])
    add("transform-points empty object", tp, "t.json", [points, lambda: write(p("t.json"), "{}")])
    add("transform-points huge number", tp, "t.json",
        [points, lambda: write(p("t.json"), '{"dimension": 1e400, "steps": []}')])
    add("transform-points points malformed", tp, "t.json",
        [lambda: write(p("t.json"), "{}"), lambda: write(p("points.csv"), "x,y\n1\n")])

    # tetwarp
    tw = lambda mesh: ["tetwarp", "--mesh", p(mesh), "-l", p("cube.csv"), "-o", p("out.vtu"), "-q"]
    cube_pairs = lambda: write(p("cube.csv"), CUBE_PAIRS)
    node = "5 3 0 0\n1 -5 -5 -5\n2 5 -5 -5\n3 -5 5 -5\n4 -5 -5 5\n5 5 5 5\n"
    for name, node_text, ele_text in (("index", node, "1 4 0\n1 1 2 3 9\n"), ("count", node, "2000000000 4 0\n1 1 2 3 4\n"),
                                      ("truncated", "5 3 0 0\n1 0 0 0\n", "1 4 0\n1 1 2 3 4\n"),
                                      ("text", node, "1 4 0\n1 1 two 3 4\n")):
        add("tetwarp .node/.ele " + name, tw("m.node"), "m.", [cube_pairs, lambda n=node_text: write(p("m.node"), n),
                                                                lambda e=ele_text: write(p("m.ele"), e)])
    add("tetwarp OFF huge counts", tw("cube.off"), "cube.off", [cube_pairs, lambda: write(p("cube.off"), "OFF\n2000000000 1 0\n0 0 0\n")])
    add("tetwarp OFF index out of range", tw("cube.off"), "cube.off",
        [cube_pairs, lambda: write(p("cube.off"), CUBE_OFF.replace("3 0 2 1\n", "3 0 2 99\n"))])
    add("tetwarp OBJ nan vertex", tw("cube.obj"), "cube.obj",
        [cube_pairs, lambda: write(p("cube.obj"), "v 0 0 0\nv nan 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")])
    add("tetwarp STL truncated binary", tw("cube.stl"), "cube.stl",
        [cube_pairs, lambda: write(p("cube.stl"), b"\0" * 80 + struct.pack("<I", 1000000) + b"\0" * 100)])
    add("tetwarp PLY truncated", tw("cube.ply"), "cube.ply",
        [cube_pairs, lambda: write(p("cube.ply"), "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\n"
                                   "property float y\nproperty float z\nelement face 12\nproperty list uchar int vertex_indices\n"
                                   "end_header\n0 0 0\n1 0 0\n")])
    add("tetwarp max-volume tiny", tw("cube.off") + ["--max-volume", "1e-300"], None,
        [cube_pairs, lambda: write(p("cube.off"), CUBE_OFF)])
    add("tetwarp tolerance -1", tw("cube.off") + ["--tolerance", "-1"], "--tolerance",
        [cube_pairs, lambda: write(p("cube.off"), CUBE_OFF)])

    # surface commands
    for command in (["smooth", "--mesh", p("s.off"), "-o", p("o.off")],
                    ["partition", "--before", p("s.off"), "-l", p("cube.csv"), "-o", p("o.vtp")],
                    ["skinslide", "--before", p("s.off"), "-l", p("cube.csv"), "-o", p("o.off")]):
        for name, text in (("empty", ""), ("huge counts", "OFF\n2000000000 2000000000 0\n"),
                           ("index out of range", OFF_TETRA.replace("3 1 2 3\n", "3 1 2 7\n")),
                           ("nan vertex", OFF_TETRA.replace("1 0 0\n", "nan 0 0\n"))):
            add("%s OFF %s" % (command[0], name), command, "s.off",
                [cube_pairs, lambda t=text: write(p("s.off"), t)])
    # 2-D commands
    signature = bytes.fromhex("89504e470d0a1a0a")  # a PNG signature and nothing else
    add("deform2d truncated png", ["deform2d", "--image", p("i.png"), "--constraints", p("c.csv"), "-o", p("o.png")],
        "i.png", [lambda: write(p("i.png"), signature), lambda: write(p("c.csv"), "x,y,target_x,target_y\n1,1,2,2\n")])
    add("deform2d constraints nan", ["deform2d", "--image", p("g.png"), "--constraints", p("c.csv"), "-o", p("o.png")],
        "c.csv", [lambda: png(p("g.png")), lambda: write(p("c.csv"), "x,y,target_x,target_y\nnan,1,2,2\n")])
    add("deform2d png IDAT cut", ["deform2d", "--image", p("g.png"), "--constraints", p("c.csv"), "-o", p("o.png")],
        "g.png", [lambda: write(p("g.png"), open(png(p("g.png")), "rb").read()[:60]),
                  lambda: write(p("c.csv"), "x,y,target_x,target_y\n1,1,2,2\n")])
    add("magnify roi nan", ["magnify", "--image", p("i.png"), "--roi", "nan", "1", "2", "2", "-o", p("o.png")],
        "--roi", [lambda: write(p("i.png"), signature)])
    square = "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n"
    add("texmap constraints out of range", ["texmap", "--mesh", p("s.off"), "--constraints", p("c.csv"), "-o", p("o.obj")],
        "c.csv", [lambda: write(p("s.off"), square), lambda: write(p("c.csv"), "vertex,u,v\n99,0,0\n")])
    add("texmap constraints nan", ["texmap", "--mesh", p("s.off"), "--constraints", p("c.csv"), "-o", p("o.obj")],
        "c.csv", [lambda: write(p("s.off"), square), lambda: write(p("c.csv"), "vertex,u,v\n1,nan,0\n")])
    add("isosurface label absent", ["isosurface", "-i", p("moving.mha"), "--label", "1e30", "-o", p("o.vtp")],
        None, [image])
    add("demo landmarks BOM and CR", ["demo", "-l", p("bom.csv"), "-q"], None,
        [lambda: write(p("bom.csv"), ("\ufeff" + GOOD_PAIRS).replace("\n", "\r").encode())])
    return c


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    binary = os.path.abspath(sys.argv[1])
    work = os.path.abspath(sys.argv[2])
    only = sys.argv[4] if len(sys.argv) > 4 and sys.argv[3] == "--only" else None
    failures = []
    tried = 0
    probe_cases = cases(os.path.join(work, "case"))
    for name, args, expect, setup in probe_cases:
        if only and only not in name:
            continue
        folder = os.path.join(work, "case")
        shutil.rmtree(folder, ignore_errors=True)
        os.makedirs(folder)
        for step in setup:
            step()
        before = sorted(os.listdir(folder))
        tried += 1
        try:
            run = subprocess.run([binary] + args, capture_output=True, timeout=TIMEOUT)
            status, err = run.returncode, run.stderr.decode(errors="replace")
        except subprocess.TimeoutExpired:
            status, err = "timeout", ""
        after = sorted(os.listdir(folder))
        # Cases that may succeed (expect None): any status 0-2, but never a signal, a time-out or a stray file.
        problems = []
        if status == "timeout":
            problems.append("no answer within %d s" % TIMEOUT)
        elif status < 0 or status > 2:
            problems.append("exit status %s" % status)
        elif expect is not None and status == 0:
            problems.append("exit 0")
        if expect is not None and status not in (0, "timeout") and expect not in err:
            problems.append("'%s' not in the message" % expect)
        hidden = [f for f in after if f.startswith(".foldfree") or ".tmp-" in f]
        if hidden:
            problems.append("temporary files left: %s" % hidden)
        if expect is not None and after != before:
            problems.append("files changed: %s" % sorted(set(after) ^ set(before)))
        line = "%-45s %s" % (name, "ok" if not problems else "FAIL: " + "; ".join(problems))
        print(line + ("" if not problems else "\n    " + err.strip().replace("\n", "\n    ")[:600]), flush=True)
        if problems:
            failures.append(name)
    shutil.rmtree(os.path.join(work, "case"), ignore_errors=True)
    print("%d cases tried, %d behaved, %d did not" % (tried, tried - len(failures), len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
