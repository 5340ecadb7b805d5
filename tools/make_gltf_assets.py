#!/usr/bin/python3
"""(Re)creates the glTF demo room and the glTF / Draco loader test inputs.

Run from the checkout:   /usr/bin/python3 tools/make_gltf_assets.py

Writes
  assets/meshes/room.glb, assets/scenes/gltf_room.json     the demo room
  tests/data/gltf/*                                        glTF loader inputs (README.md there)
  tests/data/draco/*                                       Draco loader inputs (README.md there)

Needs numpy, PIL (for the one JPEG), /usr/bin/draco_encoder and
/usr/bin/draco_decoder (Debian's draco 1.5.5) and the read-only Draco / glTF
samples in ../shared/data/draco (LUCENT_DRACO_SAMPLES overrides the folder).
Everything is deterministic: the same inputs give byte-identical outputs.
Each file is checked after it is written (a small structural glTF validator
below, and draco_decoder on every Draco payload, under a 2 GiB address-space limit for
the huge-count file).

Draco bitstream notes (checked against google/draco's src/draco/compression:
point_cloud/point_cloud_decoder.cc DecodeHeader and DecodePointAttributes,
mesh/mesh_sequential_decoder.cc DecodeConnectivity, attributes/
attributes_decoder.cc DecodeAttributesDecoderData; format 2.2):

  offset 0   "DRACO"              5 bytes
  offset 5   version major, minor 1 byte each (2, 2)
  offset 7   encoder type         1 byte (0 point cloud, 1 triangular mesh)
  offset 8   encoder method       1 byte (0 sequential, 1 edgebreaker)
  offset 9   flags                uint16 LE (0x8000: metadata follows)
  offset 11  sequential meshes:  num_faces varint (LEB128), num_points varint,
             connectivity method 1 byte (0 entropy-coded indices,
             1 raw indices: uint8 if num_points < 256, uint16 if < 2^16,
             varint if < 2^21, else uint32; 3 per face)
  then       num_attribute_decoders uint8; per decoder num_attributes varint
             and per attribute: type u8 (0 POSITION, 1 NORMAL, 2 COLOR,
             3 TEX_COORD, 4 GENERIC), data type u8 (9 = float32),
             components u8, normalized u8, unique id varint; then (sequential
             controller) one decoder-type byte per attribute.

Attribute unique ids: draco_encoder reads an .obj with ObjDecoder, which adds
POSITION, then TEX_COORD (only if there are vt lines), then NORMAL (only if
there are vn lines), and each attribute's unique id is its attribute index.
The room's sphere .obj has v and vn only, so POSITION = 0, NORMAL = 1.
The script checks this on the bytes: it encodes the same .obj a second time
sequentially (-cl 0, raw indices) and reads the attribute descriptors with
the layout above, and it finds the same descriptors in the edgebreaker file.
"""
import base64
import hashlib
import json
import math
import os
import resource
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SAMPLES = os.environ.get("LUCENT_DRACO_SAMPLES",
                         os.path.normpath(os.path.join(ROOT, "..", "shared", "data", "draco")))
DRACO_ENCODER = "/usr/bin/draco_encoder"
DRACO_DECODER = "/usr/bin/draco_decoder"

MESHES = os.path.join(ROOT, "assets", "meshes")
SCENES = os.path.join(ROOT, "assets", "scenes")
TILES = os.path.join(ROOT, "assets", "textures", "tiles.png")
GLTF_DIR = os.path.join(ROOT, "tests", "data", "gltf")
DRACO_DIR = os.path.join(ROOT, "tests", "data", "draco")

GENERATOR = "lucent tools/make_gltf_assets.py"

# glTF enums
BYTE, UBYTE, SHORT, USHORT, UINT, FLOAT = 5120, 5121, 5122, 5123, 5125, 5126
ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963
NEAREST, LINEAR, LINEAR_MIPMAP_LINEAR = 9728, 9729, 9987
REPEAT, CLAMP_TO_EDGE = 10497, 33071
POINTS, LINES, TRIANGLES = 0, 1, 4
COMPONENT_SIZE = {BYTE: 1, UBYTE: 1, SHORT: 2, USHORT: 2, UINT: 4, FLOAT: 4}
COMPONENT_FMT = {BYTE: "b", UBYTE: "B", SHORT: "h", USHORT: "H", UINT: "I", FLOAT: "f"}
TYPE_COUNT = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
NUMPY_TYPE = {UBYTE: np.uint8, USHORT: np.uint16, UINT: np.uint32, FLOAT: np.float32}

written = []  # every file this run wrote, for the summary


# ----------------------------------------------------------------------------
# small helpers

def fail(msg):
    sys.exit("make_gltf_assets.py: " + msg)


def check(cond, msg):
    if not cond:
        fail("check failed: " + msg)


def rel(path):
    return os.path.relpath(path, ROOT)


def write_bytes(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)
    written.append(path)


def write_text(path, text):
    write_bytes(path, text.encode("utf-8"))


def pad4(n):
    return (n + 3) & ~3


def varint(v):
    """Unsigned LEB128, as Draco's EncodeVarint writes it."""
    out = bytearray()
    while True:
        b = v & 0x7F
        v >>= 7
        if v:
            out.append(b | 0x80)
        else:
            out.append(b)
            return bytes(out)


def read_varint(data, pos):
    v, shift = 0, 0
    while True:
        b = data[pos]
        pos += 1
        v |= (b & 0x7F) << shift
        shift += 7
        if not b & 0x80:
            return v, pos


def f32(x):
    """x rounded to float32, as a Python float (exact in JSON)."""
    return float(np.float32(x))


def normalize(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def quat_to_matrix(q):
    x, y, z, w = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def node_matrix(node):
    """A glTF node's local matrix: matrix (column-major) or T * R * S."""
    if "matrix" in node:
        return np.array(node["matrix"], dtype=np.float64).reshape(4, 4).T
    m = np.eye(4)
    m[:3, :3] = quat_to_matrix(node.get("rotation", [0, 0, 0, 1])) @ np.diag(node.get("scale", [1, 1, 1]))
    m[:3, 3] = node.get("translation", [0, 0, 0])
    return m


def world_matrices(gltf):
    """World matrix of every node reachable from the default scene."""
    out = {}

    def walk(i, parent):
        m = parent @ node_matrix(gltf["nodes"][i])
        out[i] = m
        for c in gltf["nodes"][i].get("children", []):
            walk(c, m)

    for root in gltf["scenes"][gltf.get("scene", 0)]["nodes"]:
        walk(root, np.eye(4))
    return out


def png_bytes(width, height, rgba_rows):
    """An RGBA8 PNG from rows of (r, g, b, a) tuples: pure zlib + struct."""
    raw = b"".join(b"\x00" + bytes(c for px in row for c in px) for row in rgba_rows)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9)) +
            chunk(b"IEND", b""))


def run(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, **kw)


def read_ply(path):
    """draco_decoder's binary little-endian PLY: float vertex properties and
    a face list of uchar count + int/uint indices."""
    data = open(path, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").split("\n")
    check(header[1] == "format binary_little_endian 1.0", path + ": not binary LE PLY")
    nverts = nfaces = 0
    props = []
    face_fmt = None
    element = None
    for line in header:
        w = line.split()
        if w[:1] == ["element"]:
            element = w[1]
            if element == "vertex":
                nverts = int(w[2])
            elif element == "face":
                nfaces = int(w[2])
        elif w[:1] == ["property"]:
            if element == "vertex":
                check(w[1] == "float", path + ": non-float vertex property")
                props.append(w[2])
            elif element == "face":
                check(w[1:3] == ["list", "uchar"] and w[3] in ("int", "uint"), path + ": face list")
                face_fmt = "<3" + ("i" if w[3] == "int" else "I")
    verts = np.frombuffer(data, dtype="<f4", count=nverts * len(props), offset=end).reshape(nverts, len(props))
    pos = end + nverts * len(props) * 4
    faces = []
    for _ in range(nfaces):
        check(data[pos] == 3, path + ": non-triangle face")
        faces.append(struct.unpack_from(face_fmt, data, pos + 1))
        pos += 13
    check(pos == len(data), path + ": trailing bytes")
    return props, verts, np.array(faces, dtype=np.int64)


# ----------------------------------------------------------------------------
# Draco bitstream reading (format 2.2, see the module docstring)

ATT_NAMES = {0: "POSITION", 1: "NORMAL", 2: "COLOR", 3: "TEX_COORD", 4: "GENERIC"}


def draco_header(data):
    check(data[:5] == b"DRACO", "not a Draco stream")
    major, minor, etype, method = data[5], data[6], data[7], data[8]
    flags = struct.unpack_from("<H", data, 9)[0]
    return {"version": (major, minor), "type": etype, "method": method, "flags": flags}


def draco_sequential_layout(data):
    """Counts, their byte ranges and the attribute descriptors of a
    sequential 2.2 mesh with raw (method 1) indices."""
    h = draco_header(data)
    check(h["version"] == (2, 2) and h["type"] == 1 and h["method"] == 0 and not h["flags"] & 0x8000,
          "expected a sequential 2.2 mesh without metadata")
    pos = 11
    faces_at = pos
    num_faces, pos = read_varint(data, pos)
    points_at = pos
    num_points, pos = read_varint(data, pos)
    conn_method = data[pos]
    pos += 1
    check(conn_method == 1, "expected raw (uncompressed) sequential indices")
    indices_at = pos
    if num_points < 256:
        idx = list(data[pos:pos + 3 * num_faces])
        pos += 3 * num_faces
    elif num_points < 1 << 16:
        idx = list(struct.unpack_from("<%dH" % (3 * num_faces), data, pos))
        pos += 6 * num_faces
    elif num_points < 1 << 21:
        idx = []
        for _ in range(3 * num_faces):
            v, pos = read_varint(data, pos)
            idx.append(v)
    else:
        idx = list(struct.unpack_from("<%dI" % (3 * num_faces), data, pos))
        pos += 12 * num_faces
    attributes_at = pos
    num_decoders = data[pos]
    pos += 1
    atts = []
    for _ in range(num_decoders):
        n, pos = read_varint(data, pos)
        for _ in range(n):
            att_type, dtype, ncomp, normalized = data[pos:pos + 4]
            uid, pos = read_varint(data, pos + 4)
            atts.append({"type": ATT_NAMES.get(att_type, att_type), "data_type": dtype,
                         "components": ncomp, "normalized": normalized, "unique_id": uid})
        pos += n  # one sequential decoder-type byte per attribute
    return {"num_faces": num_faces, "faces_at": faces_at, "num_points": num_points, "points_at": points_at,
            "indices_at": indices_at, "indices": idx, "attributes_at": attributes_at, "attributes": atts,
            "data_at": pos}


def draco_decode(drc_bytes, tmp, name):
    """Decodes with draco_decoder; returns read_ply's result or None on failure."""
    src = os.path.join(tmp, name + ".drc")
    out = os.path.join(tmp, name + ".ply")
    with open(src, "wb") as f:
        f.write(drc_bytes)
    if os.path.exists(out):
        os.remove(out)
    r = run([DRACO_DECODER, "-i", src, "-o", out])
    if r.returncode != 0 or not os.path.exists(out):
        return None, r.stdout.decode(errors="replace").strip()
    return read_ply(out), r.stdout.decode(errors="replace").strip()


# ----------------------------------------------------------------------------
# glTF building

class Builder:
    """One glTF buffer and its bufferViews / accessors, 4-byte aligned."""

    def __init__(self):
        self.bin = bytearray()
        self.views = []
        self.accessors = []

    def view(self, data, target=None, stride=None):
        self.bin += b"\x00" * (pad4(len(self.bin)) - len(self.bin))
        v = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if stride is not None:
            v["byteStride"] = stride
        if target is not None:
            v["target"] = target
        self.bin += data
        self.views.append(v)
        return len(self.views) - 1

    def accessor(self, view, ctype, count, type_, offset=0, mn=None, mx=None, name=None):
        a = {}
        if view is not None:
            a["bufferView"] = view
            if offset:
                a["byteOffset"] = offset
        a["componentType"] = ctype
        a["count"] = count
        a["type"] = type_
        if mn is not None:
            a["min"], a["max"] = mn, mx
        if name:
            a["name"] = name
        self.accessors.append(a)
        return len(self.accessors) - 1

    def floats(self, array, type_, bounds=False, target=ARRAY_BUFFER):
        arr = np.ascontiguousarray(array, dtype="<f4")
        v = self.view(arr.tobytes(), target)
        mn = mx = None
        if bounds:
            mn = [float(x) for x in arr.min(axis=0)]
            mx = [float(x) for x in arr.max(axis=0)]
        return self.accessor(v, FLOAT, len(arr), type_, mn=mn, mx=mx)

    def indices(self, idx, ctype=USHORT):
        arr = np.ascontiguousarray(np.asarray(idx).reshape(-1), dtype=np.dtype(NUMPY_TYPE[ctype]).newbyteorder("<"))
        v = self.view(arr.tobytes(), ELEMENT_ARRAY_BUFFER)
        return self.accessor(v, ctype, len(arr), "SCALAR")

    def finish(self):
        self.bin += b"\x00" * (pad4(len(self.bin)) - len(self.bin))
        return bytes(self.bin)


def asset():
    return {"version": "2.0", "generator": GENERATOR}


def glb_bytes(gltf, bin_data):
    """GLB 2.0: 12-byte header, JSON chunk padded with spaces, BIN chunk
    padded with zeros, every chunk length a multiple of 4."""
    js = json.dumps(gltf, separators=(",", ":")).encode("utf-8")
    js += b" " * (pad4(len(js)) - len(js))
    bn = bin_data + b"\x00" * (pad4(len(bin_data)) - len(bin_data))
    total = 12 + 8 + len(js) + 8 + len(bn)
    return (struct.pack("<4sII", b"glTF", 2, total) + struct.pack("<I4s", len(js), b"JSON") + js +
            struct.pack("<I4s", len(bn), b"BIN\x00") + bn)


def parse_glb(data):
    """(json, bin) of a GLB, checking the container rules."""
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    check(magic == b"glTF" and version == 2 and length == len(data), "GLB header")
    jl, jt = struct.unpack_from("<I4s", data, 12)
    check(jt == b"JSON" and jl % 4 == 0, "GLB JSON chunk")
    js = data[20:20 + jl]
    check(b"\x00" not in js, "JSON chunk padded with spaces, not zeros")
    gltf = json.loads(js)
    pos = 20 + jl
    bin_data = None
    if pos < len(data):
        bl, bt = struct.unpack_from("<I4s", data, pos)
        check(bt == b"BIN\x00" and bl % 4 == 0 and pos + 8 + bl == len(data), "GLB BIN chunk")
        bin_data = data[pos + 8:pos + 8 + bl]
        blen = gltf["buffers"][0]["byteLength"]
        check(blen <= bl <= blen + 3, "buffer 0 byteLength against the BIN chunk")
        bin_data = bin_data[:blen]
    return gltf, bin_data


def data_uri(data, mime="application/octet-stream"):
    return "data:%s;base64,%s" % (mime, base64.b64encode(data).decode("ascii"))


def pretty(o, ind=0):
    """JSON with two-space indents and arrays of numbers kept on one line."""
    sp = " " * ind
    if isinstance(o, dict) and o:
        return "{\n" + ",\n".join("%s  %s: %s" % (sp, json.dumps(k), pretty(v, ind + 2)) for k, v in o.items()) + \
            "\n" + sp + "}"
    if isinstance(o, list) and o and any(isinstance(x, (dict, list)) for x in o):
        return "[\n" + ",\n".join(sp + "  " + pretty(x, ind + 2) for x in o) + "\n" + sp + "]"
    return json.dumps(o, separators=(", ", ": "))


def write_gltf(path, gltf):
    write_text(path, pretty(gltf) + "\n")


# ----------------------------------------------------------------------------
# a structural validator for what this script writes (not a full glTF
# validator: the rules these files rely on, and the ones the bad files break)

class Invalid(Exception):
    pass


def load_buffers(gltf, base, glb_bin):
    out = []
    for i, b in enumerate(gltf.get("buffers", [])):
        uri = b.get("uri")
        if uri is None:
            if i != 0 or glb_bin is None:
                raise Invalid("buffer %d: no uri and no GLB BIN chunk" % i)
            data = glb_bin
        elif uri.startswith("data:"):
            data = base64.b64decode(uri.split(",", 1)[1])
        else:
            p = os.path.join(base, uri)
            if not os.path.isfile(p):
                raise Invalid("buffer %d: missing file %s" % (i, uri))
            data = open(p, "rb").read()
        if len(data) < b["byteLength"]:
            raise Invalid("buffer %d: byteLength %d > %d bytes present" % (i, b["byteLength"], len(data)))
        out.append(data[:b["byteLength"]])
    return out


def accessor_values(gltf, buffers, ai, draco_counts=None):
    a = gltf["accessors"][ai]
    ncomp = TYPE_COUNT[a["type"]]
    csize = COMPONENT_SIZE[a["componentType"]]
    elem = ncomp * csize
    if "bufferView" not in a:
        return None  # Draco-filled (or zeros)
    v = gltf["bufferViews"][a["bufferView"]]
    buf = gltf["buffers"][v["buffer"]]
    if v.get("byteOffset", 0) + v["byteLength"] > buf["byteLength"]:
        raise Invalid("bufferView %d: byteOffset + byteLength %d past buffer %d's byteLength %d" % (
            a["bufferView"], v.get("byteOffset", 0) + v["byteLength"], v["buffer"], buf["byteLength"]))
    if v.get("byteOffset", 0) % 4:
        raise Invalid("bufferView %d: byteOffset not 4-aligned" % a["bufferView"])
    stride = v.get("byteStride", elem)
    if "byteStride" in v and (stride % 4 or not 4 <= stride <= 252 or stride < elem):
        raise Invalid("bufferView %d: bad byteStride" % a["bufferView"])
    off = a.get("byteOffset", 0)
    if (v.get("byteOffset", 0) + off) % csize:
        raise Invalid("accessor %d: misaligned" % ai)
    if a["count"] < 1:
        raise Invalid("accessor %d: count < 1" % ai)
    need = off + stride * (a["count"] - 1) + elem
    if need > v["byteLength"]:
        raise Invalid("accessor %d: needs %d bytes of bufferView %d, which has %d" % (
            ai, need, a["bufferView"], v["byteLength"]))
    data = buffers[v["buffer"]]
    start = v.get("byteOffset", 0) + off
    fmt = "<" + COMPONENT_FMT[a["componentType"]] * ncomp
    vals = [struct.unpack_from(fmt, data, start + i * stride) for i in range(a["count"])]
    return np.array(vals, dtype=np.float64 if a["componentType"] == FLOAT else np.int64)


def validate(path, supported_exts=("KHR_draco_mesh_compression", "KHR_lights_punctual")):
    """Raises Invalid on the first problem; returns (gltf, buffers, warnings)."""
    data = open(path, "rb").read()
    base = os.path.dirname(path)
    if data[:4] == b"glTF":
        gltf, glb_bin = parse_glb(data)
    else:
        try:
            gltf = json.loads(data)
        except ValueError as e:
            raise Invalid("not JSON: %s" % e)
        glb_bin = None
    warnings = []
    if gltf.get("asset", {}).get("version") != "2.0":
        raise Invalid("asset.version is not 2.0")
    for e in gltf.get("extensionsRequired", []):
        if e not in gltf.get("extensionsUsed", []):
            raise Invalid("required extension %s not in extensionsUsed" % e)
        if e not in supported_exts:
            raise Invalid("required extension %s not supported" % e)
    for e in gltf.get("extensionsUsed", []):
        if e not in supported_exts:
            warnings.append("optional extension %s ignored" % e)
    buffers = load_buffers(gltf, base, glb_bin)
    for vi, v in enumerate(gltf.get("bufferViews", [])):
        if v.get("byteOffset", 0) + v["byteLength"] > gltf["buffers"][v["buffer"]]["byteLength"]:
            raise Invalid("bufferView %d past its buffer" % vi)
    for ii, img in enumerate(gltf.get("images", [])):
        if "uri" in img:
            if not img["uri"].startswith("data:") and not os.path.isfile(os.path.join(base, img["uri"])):
                raise Invalid("image %d: missing file %s" % (ii, img["uri"]))
        else:
            if img.get("mimeType") not in ("image/png", "image/jpeg"):
                raise Invalid("image %d: bufferView image without image/png or image/jpeg" % ii)
            v = gltf["bufferViews"][img["bufferView"]]
            blob = buffers[v["buffer"]][v.get("byteOffset", 0):v.get("byteOffset", 0) + v["byteLength"]]
            if img["mimeType"] == "image/png" and blob[:8] != b"\x89PNG\r\n\x1a\n":
                raise Invalid("image %d: not a PNG" % ii)
    for ni, n in enumerate(gltf.get("nodes", [])):
        if "skin" in n:
            raise Invalid("node %d: skins are not supported" % ni)
        if "matrix" in n and any(k in n for k in ("translation", "rotation", "scale")):
            raise Invalid("node %d: matrix and TRS" % ni)
    triangles = 0
    for mi, m in enumerate(gltf.get("meshes", [])):
        for pi, p in enumerate(m["primitives"]):
            where = "meshes[%d].primitives[%d]" % (mi, pi)
            if "targets" in p:
                raise Invalid(where + ": morph targets are not supported")
            if any(k.startswith(("JOINTS_", "WEIGHTS_")) for k in p["attributes"]):
                raise Invalid(where + ": skinning attributes are not supported")
            mode = p.get("mode", TRIANGLES)
            if mode not in (TRIANGLES, 5, 6):
                warnings.append(where + ": mode %d skipped" % mode)
                continue
            if "POSITION" not in p["attributes"]:
                raise Invalid(where + ": no POSITION")
            pa = gltf["accessors"][p["attributes"]["POSITION"]]
            if pa["componentType"] != FLOAT or pa["type"] != "VEC3" or "min" not in pa or "max" not in pa:
                raise Invalid(where + ": POSITION must be float VEC3 with min/max")
            draco = p.get("extensions", {}).get("KHR_draco_mesh_compression")
            if draco:
                for k in p["attributes"]:
                    if k not in draco["attributes"]:
                        continue
                    if "bufferView" in gltf["accessors"][p["attributes"][k]]:
                        raise Invalid(where + ": compressed accessor with a bufferView")
                continue  # checked against draco_decoder elsewhere
            pos = accessor_values(gltf, buffers, p["attributes"]["POSITION"])
            if not np.all(np.isfinite(pos)):
                raise Invalid(where + ": non-finite POSITION")
            mn = np.array(pa["min"]) ; mx = np.array(pa["max"])
            if not (np.array_equal(pos.min(axis=0), mn) and np.array_equal(pos.max(axis=0), mx)):
                raise Invalid(where + ": POSITION min/max do not match the data")
            for k, ai in p["attributes"].items():
                vals = accessor_values(gltf, buffers, ai)
                if len(vals) != len(pos):
                    raise Invalid(where + ": %s count differs from POSITION" % k)
            if "indices" in p:
                idx = accessor_values(gltf, buffers, p["indices"])
                if gltf["accessors"][p["indices"]]["componentType"] not in (UBYTE, USHORT, UINT):
                    raise Invalid(where + ": bad index type")
                if idx.max() >= len(pos):
                    raise Invalid(where + ": index %d past %d vertices" % (idx.max(), len(pos)))
                n = len(idx)
            else:
                n = len(pos)
            if mode == TRIANGLES and n % 3:
                raise Invalid(where + ": TRIANGLES count not a multiple of 3")
            triangles += n // 3 if mode == TRIANGLES else n - 2
    if triangles == 0 and not any(p.get("extensions", {}).get("KHR_draco_mesh_compression")
                                  for m in gltf.get("meshes", []) for p in m["primitives"]):
        raise Invalid("no triangles to draw")
    return gltf, buffers, warnings


# ----------------------------------------------------------------------------
# geometry

def quad(origin, u, v, uv_scale=(1, 1)):
    """Four corners origin, +u, +u+v, +v (CCW seen from normalize(cross(u, v))),
    flat normals, texcoords 0..uv_scale along u and v, two triangles."""
    o, u, v = (np.asarray(x, dtype=np.float64) for x in (origin, u, v))
    p = np.array([o, o + u, o + u + v, o + v])
    n = normalize(np.cross(u, v))
    t = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float64) * uv_scale
    return p, np.tile(n, (4, 1)), t, np.array([0, 1, 2, 0, 2, 3])


def check_winding(p, n, idx):
    for a, b, c in np.asarray(idx).reshape(-1, 3):
        fn = np.cross(p[b] - p[a], p[c] - p[a])
        check(np.dot(fn, n[a]) > 0, "triangle wound against its normal")


def uv_sphere(radius, segments, rings):
    """Shared vertices (one per pole), smooth normals, CCW outward."""
    pts = [(0.0, radius, 0.0)]
    for r in range(1, rings):
        theta = math.pi * r / rings
        for s in range(segments):
            phi = 2 * math.pi * s / segments
            pts.append((radius * math.sin(theta) * math.cos(phi), radius * math.cos(theta),
                        -radius * math.sin(theta) * math.sin(phi)))
    pts.append((0.0, -radius, 0.0))
    pts = np.array(pts)
    south = len(pts) - 1

    def ring(r, s):  # r in 1..rings-1
        return 1 + (r - 1) * segments + s % segments

    tris = []
    for s in range(segments):
        tris.append((0, ring(1, s), ring(1, s + 1)))
        for r in range(1, rings - 1):
            a, b, c, d = ring(r, s), ring(r + 1, s), ring(r + 1, s + 1), ring(r, s + 1)
            tris += [(a, b, c), (a, c, d)]
        tris.append((ring(rings - 1, s), south, ring(rings - 1, s + 1)))
    tris = np.array(tris)
    normals = pts / radius
    for a, b, c in tris:
        fn = np.cross(pts[b] - pts[a], pts[c] - pts[a])
        check(np.dot(fn, pts[a] + pts[b] + pts[c]) > 0, "sphere triangle wound inward")
    return pts, normals, tris


# ----------------------------------------------------------------------------
# A. the room

SPHERE_RADIUS, SPHERE_SEGMENTS, SPHERE_RINGS = 0.8, 24, 16
GROUP_TRANSLATION = [0.0, 0.5, 0.0]       # pedestal group: box centre
SPHERE_TRANSLATION = [0.0, 1.3, 0.0]      # in the group: rests on the box top
SPOT_POSITION = [0.0, 3.8, 2.5]
SPOT_TARGET = [0.0, 1.8, 0.0]             # the sphere's centre in the world


def encode_sphere(tmp):
    pts, nrm, tris = uv_sphere(SPHERE_RADIUS, SPHERE_SEGMENTS, SPHERE_RINGS)
    obj = os.path.join(tmp, "sphere.obj")
    with open(obj, "w") as f:
        f.write("# UV sphere r=%g %dx%d, smooth normals; v and vn only (no o/usemtl lines)\n" % (
            SPHERE_RADIUS, SPHERE_SEGMENTS, SPHERE_RINGS))
        for p in pts:
            f.write("v %.7f %.7f %.7f\n" % tuple(p))
        for n in nrm:
            f.write("vn %.7f %.7f %.7f\n" % tuple(n))
        for t in tris + 1:
            f.write("f %d//%d %d//%d %d//%d\n" % (t[0], t[0], t[1], t[1], t[2], t[2]))
    eb = os.path.join(tmp, "sphere.drc")
    seq = os.path.join(tmp, "sphere_seq.drc")
    for out, cl in ((eb, "7"), (seq, "0")):
        r = run([DRACO_ENCODER, "-i", obj, "-o", out, "-cl", cl, "-qp", "14", "-qn", "10"])
        check(r.returncode == 0, "draco_encoder failed: " + r.stdout.decode(errors="replace"))
    drc = open(eb, "rb").read()
    h = draco_header(drc)
    check(h["version"] == (2, 2) and h["type"] == 1 and h["method"] == 1, "sphere: expected edgebreaker 2.2")
    # Attribute unique ids, read from the sequential encoding of the same .obj.
    lay = draco_sequential_layout(open(seq, "rb").read())
    ids = {a["type"]: a["unique_id"] for a in lay["attributes"]}
    check(sorted(ids) == ["NORMAL", "POSITION"], "sphere attributes: %s" % lay["attributes"])
    check(ids == {"POSITION": 0, "NORMAL": 1}, "unexpected unique ids %s" % ids)
    # The same descriptors (type, float32, 3 components, not normalized, id) in the edgebreaker stream.
    for name, t in (("POSITION", 0), ("NORMAL", 1)):
        check(bytes([t, 9, 3, 0]) + varint(ids[name]) in drc, "edgebreaker stream lacks the %s descriptor" % name)
    decoded, msg = draco_decode(drc, tmp, "sphere_check")
    check(decoded is not None, "draco_decoder refused the sphere: " + msg)
    props, verts, faces = decoded
    check(props == ["x", "y", "z", "nx", "ny", "nz"], "decoded sphere properties %s" % props)
    check(len(faces) == len(tris), "decoded face count")
    r = np.linalg.norm(verts[:, :3], axis=1)
    check(np.all(np.abs(r - SPHERE_RADIUS) < 1e-3), "decoded sphere radius")
    return drc, ids, verts, faces, lay


def make_room(tmp):
    b = Builder()
    materials = [
        {"name": "floor_tiles", "pbrMetallicRoughness": {
            "baseColorFactor": [0.8, 0.8, 0.8, 1.0], "baseColorTexture": {"index": 0},
            "metallicFactor": 0.0, "roughnessFactor": 1.0}},
        {"name": "walls_offwhite", "pbrMetallicRoughness": {
            "baseColorFactor": [0.92, 0.9, 0.85, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0}},
        {"name": "pedestal_slate", "pbrMetallicRoughness": {
            "baseColorFactor": [0.35, 0.42, 0.55, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0}},
        {"name": "sphere_red", "pbrMetallicRoughness": {
            "baseColorFactor": [0.85, 0.1, 0.08, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0}},
    ]
    meshes = []

    # Floor: 10 x 10 at y = 0, normal +y, texcoords 0..4, separate attribute views, UNSIGNED_SHORT indices.
    p, n, t, idx = quad([-5, 0, 5], [10, 0, 0], [0, 0, -10], (4, 4))
    check_winding(p, n, idx)
    check(np.allclose(n[0], [0, 1, 0]), "floor normal")
    meshes.append({"name": "floor", "primitives": [{
        "attributes": {"POSITION": b.floats(p, "VEC3", bounds=True), "NORMAL": b.floats(n, "VEC3"),
                       "TEXCOORD_0": b.floats(t, "VEC2")},
        "indices": b.indices(idx, USHORT), "material": 0, "mode": TRIANGLES}]})

    # Walls: one interleaved view (position, normal; byteStride 24) shared by
    # three primitives, each with its own indices (byteOffset into one index view).
    walls = [("back", [-5, 0, -5], [10, 0, 0], [0, 4, 0], [0, 0, 1]),
             ("left", [-5, 0, 5], [0, 0, -10], [0, 4, 0], [1, 0, 0]),
             ("right", [5, 0, -5], [0, 0, 10], [0, 4, 0], [-1, 0, 0])]
    wp, wn, widx = [], [], []
    for k, (_, o, u, v, expect) in enumerate(walls):
        p, n, _, idx = quad(o, u, v)
        check(np.allclose(n[0], expect), "wall normal")
        check_winding(p, n, idx)
        wp.append(p)
        wn.append(n)
        widx.append(idx + 4 * k)
    wp, wn = np.concatenate(wp), np.concatenate(wn)
    inter = np.hstack([wp, wn]).astype("<f4")
    wview = b.view(inter.tobytes(), ARRAY_BUFFER, stride=24)
    wpos = b.accessor(wview, FLOAT, 12, "VEC3", 0, [f32(x) for x in wp.min(axis=0)],
                      [f32(x) for x in wp.max(axis=0)])
    wnrm = b.accessor(wview, FLOAT, 12, "VEC3", 12)
    iview = b.view(np.concatenate(widx).astype("<u2").tobytes(), ELEMENT_ARRAY_BUFFER)
    prims = []
    for k in range(3):
        prims.append({"attributes": {"POSITION": wpos, "NORMAL": wnrm},
                      "indices": b.accessor(iview, USHORT, 6, "SCALAR", 12 * k), "material": 1,
                      "mode": TRIANGLES})
    meshes.append({"name": "walls (back, left, right)", "primitives": prims})

    # Pedestal: unit box centred on its node (the group puts it on the floor),
    # five faces (no bottom), flat normals, UNSIGNED_BYTE indices.
    h = 0.5
    faces = [([h, -h, h], [0, 0, -1], [0, 1, 0]),    # +x
             ([-h, -h, -h], [0, 0, 1], [0, 1, 0]),   # -x
             ([-h, h, h], [1, 0, 0], [0, 0, -1]),    # +y
             ([-h, -h, h], [1, 0, 0], [0, 1, 0]),    # +z
             ([h, -h, -h], [-1, 0, 0], [0, 1, 0])]   # -z
    bp, bn, bidx = [], [], []
    for k, (o, u, v) in enumerate(faces):
        p, n, _, idx = quad(o, u, v)
        centre_dir = p.mean(axis=0)
        check(np.dot(n[0], centre_dir) > 0, "box face points inward")
        check_winding(p, n, idx)
        bp.append(p)
        bn.append(n)
        bidx.append(idx + 4 * k)
    bp, bn = np.concatenate(bp), np.concatenate(bn)
    meshes.append({"name": "pedestal", "primitives": [{
        "attributes": {"POSITION": b.floats(bp, "VEC3", bounds=True), "NORMAL": b.floats(bn, "VEC3")},
        "indices": b.indices(np.concatenate(bidx), UBYTE), "material": 2, "mode": TRIANGLES}]})

    # Sphere: KHR_draco_mesh_compression only; accessors without bufferViews.
    drc, ids, verts, dfaces, lay = encode_sphere(tmp)
    dview = b.view(drc)
    spos = b.accessor(None, FLOAT, len(verts), "VEC3", mn=[float(x) for x in verts[:, :3].min(axis=0)],
                      mx=[float(x) for x in verts[:, :3].max(axis=0)])
    snrm = b.accessor(None, FLOAT, len(verts), "VEC3")
    sidx = b.accessor(None, USHORT, 3 * len(dfaces), "SCALAR")
    check(len(verts) < 65536, "sphere indices fit UNSIGNED_SHORT")
    meshes.append({"name": "sphere (Draco)", "primitives": [{
        "attributes": {"POSITION": spos, "NORMAL": snrm}, "indices": sidx, "material": 3, "mode": TRIANGLES,
        "extensions": {"KHR_draco_mesh_compression": {
            "bufferView": dview, "attributes": {"POSITION": ids["POSITION"], "NORMAL": ids["NORMAL"]}}}}]})

    # The floor texture, embedded.
    png = open(TILES, "rb").read()
    check(png[:8] == b"\x89PNG\r\n\x1a\n", "tiles.png is not a PNG")
    img_view = b.view(png)

    # Lights. glTF spots shine along the node's local -Z; rotate -Z onto the
    # direction to the sphere with a rotation about +X.
    d = normalize(np.subtract(SPOT_TARGET, SPOT_POSITION))
    check(abs(d[0]) < 1e-12, "spot direction in the y-z plane")
    theta = math.atan2(d[1], -d[2])   # Rx(theta) * (0, 0, -1) = (0, sin, -cos)
    spot_q = [math.sin(theta / 2), 0.0, 0.0, math.cos(theta / 2)]
    check(np.allclose(quat_to_matrix(spot_q) @ [0, 0, -1], d), "spot rotation")
    lights = [
        # No "range": lucent does not apply it and would warn on every run
        # of the sample (light_range.gltf tests that warning).
        {"name": "warm_point", "type": "point", "color": [1.0, 0.85, 0.7], "intensity": 8.0},
        {"name": "cool_point", "type": "point", "color": [0.6, 0.75, 1.0], "intensity": 6.0},
        {"name": "spot", "type": "spot", "color": [1.0, 0.95, 0.85], "intensity": 15.0,
         "spot": {"innerConeAngle": 0.25, "outerConeAngle": 0.45}},
    ]

    nodes = [
        {"name": "room", "children": [1, 2, 3, 7, 8]},
        {"name": "floor", "mesh": 0},
        {"name": "walls", "mesh": 1},
        {"name": "pedestal_group", "translation": GROUP_TRANSLATION, "children": [4, 5, 6]},
        {"name": "pedestal", "mesh": 2},
        {"name": "sphere", "translation": SPHERE_TRANSLATION, "mesh": 3},
        {"name": "cool_point_light", "translation": [2.5, 2.0, 1.5],
         "extensions": {"KHR_lights_punctual": {"light": 1}}},
        {"name": "warm_point_light", "translation": [-2.5, 3.0, -1.5],
         "extensions": {"KHR_lights_punctual": {"light": 0}}},
        {"name": "spot_light", "translation": SPOT_POSITION, "rotation": spot_q,
         "extensions": {"KHR_lights_punctual": {"light": 2}}},
    ]
    bin_data = b.finish()
    gltf = {
        "asset": asset(),
        "extensionsUsed": ["KHR_draco_mesh_compression", "KHR_lights_punctual"],
        "extensionsRequired": ["KHR_draco_mesh_compression"],
        "extensions": {"KHR_lights_punctual": {"lights": lights}},
        "scene": 0,
        "scenes": [{"name": "room", "nodes": [0]}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "textures": [{"sampler": 0, "source": 0}],
        "samplers": [{"magFilter": LINEAR, "minFilter": LINEAR_MIPMAP_LINEAR, "wrapS": REPEAT, "wrapT": REPEAT}],
        "images": [{"name": "tiles", "bufferView": img_view, "mimeType": "image/png"}],
        "accessors": b.accessors,
        "bufferViews": b.views,
        "buffers": [{"byteLength": len(bin_data)}],
    }
    path = os.path.join(MESHES, "room.glb")
    write_bytes(path, glb_bytes(gltf, bin_data))

    # Check: structure, the Draco bytes as stored, world-space layout.
    g, bufs, warns = validate(path)
    check(not warns, "room warnings %s" % warns)
    v = g["bufferViews"][dview]
    stored = bufs[0][v["byteOffset"]:v["byteOffset"] + v["byteLength"]]
    check(stored == drc, "stored Draco bytes")
    world = world_matrices(g)
    sphere_centre = world[5] @ [0, 0, 0, 1]
    check(np.allclose(sphere_centre[:3], SPOT_TARGET), "sphere centre in the world")
    check(np.isclose((world[4] @ [0, -0.5, 0, 1])[1], 0.0), "pedestal on the floor")
    check(np.isclose(sphere_centre[1] - SPHERE_RADIUS, 1.0), "sphere rests on the pedestal")
    report = {"lights": []}
    for ni, node in enumerate(g["nodes"]):
        ext = node.get("extensions", {}).get("KHR_lights_punctual")
        if ext:
            L = lights[ext["light"]]
            m = world[ni]
            entry = {"node": node["name"], "light": L["name"], "type": L["type"],
                     "world_position": [round(float(x), 9) for x in m[:3, 3]], "color": L["color"],
                     "intensity": L["intensity"], "range": L.get("range")}
            if L["type"] == "spot":
                entry["world_direction"] = [round(float(x), 9) for x in m[:3, :3] @ [0, 0, -1]]
                entry["spot"] = L["spot"]
            report["lights"].append(entry)
    report["draco"] = {"bytes": len(drc), "points": len(verts), "faces": len(dfaces), "ids": ids,
                       "sequential_descriptors": lay["attributes"]}
    report["glb_bytes"] = os.path.getsize(path)

    scene = {
        "version": 1,
        "camera": {"position": [0, 3.0, 6.5], "target": [0, 1.3, -0.5], "up": [0, 1, 0],
                   "fov_y_deg": 55, "near": 0.1, "far": 100},
        "ambient": [0.05, 0.05, 0.05],
        "surfaces": [{"gltf": "../meshes/room.glb"}],
    }
    write_text(os.path.join(SCENES, "gltf_room.json"), pretty(scene) + "\n")
    return report


# ----------------------------------------------------------------------------
# B. glTF test inputs

def unit_quad():
    """The unit square in the xy plane, normal +z, CCW; texcoords with t = 0
    at the top (glTF): (0,1) (1,1) (1,0) (0,0)."""
    p = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=np.float64)
    n = np.tile([0.0, 0.0, 1.0], (4, 1))
    t = np.array([[0, 1], [1, 1], [1, 0], [0, 0]], dtype=np.float64)
    return p, n, t, np.array([0, 1, 2, 0, 2, 3])


def simple_gltf(b, prim_attrs, indices=None, mode=TRIANGLES, material=None, nodes=None, extra=None):
    prim = {"attributes": prim_attrs, "mode": mode}
    if indices is not None:
        prim["indices"] = indices
    if material is not None:
        prim["material"] = material
    g = {"asset": asset(), "scene": 0, "scenes": [{"nodes": [0]}],
         "nodes": nodes or [{"name": "quad", "mesh": 0}],
         "meshes": [{"name": "quad", "primitives": [prim]}]}
    if extra:
        g.update(extra)
    bin_data = b.finish()
    g["accessors"] = b.accessors
    g["bufferViews"] = b.views
    g["buffers"] = [{"byteLength": len(bin_data), "uri": data_uri(bin_data)}]
    return g


def basic_quad(with_uv=True, uv_scale=1.0):
    b = Builder()
    p, n, t, idx = unit_quad()
    attrs = {"POSITION": b.floats(p, "VEC3", bounds=True), "NORMAL": b.floats(n, "VEC3")}
    if with_uv:
        attrs["TEXCOORD_0"] = b.floats(t * uv_scale, "VEC2")
    return b, attrs, b.indices(idx, USHORT)


def textured_quad(image, wrap, uv_scale, filt=NEAREST):
    b, attrs, ind = basic_quad(True, uv_scale)
    extra = {"materials": [{"name": "textured", "pbrMetallicRoughness": {
                 "baseColorFactor": [1, 1, 1, 1], "baseColorTexture": {"index": 0},
                 "metallicFactor": 0.0, "roughnessFactor": 1.0}}],
             "textures": [{"sampler": 0, "source": 0}],
             "samplers": [{"magFilter": filt, "minFilter": filt, "wrapS": wrap, "wrapT": wrap}],
             "images": [image]}
    return simple_gltf(b, attrs, ind, material=0, extra=extra)


NPOT_W, NPOT_H = 3, 5


def npot_texel(x, y):
    return (x * 127 if x < 2 else 255, y * 63 if y < 4 else 255, 255 - 40 * x - 20 * y, 255)


def expect_invalid(path, fragment):
    try:
        validate(path)
    except Invalid as e:
        check(fragment in str(e), "%s refused for the wrong reason: %s" % (rel(path), e))
        return str(e)
    fail("%s was not refused" % rel(path))


def make_gltf_tests():
    notes = {}
    os.makedirs(GLTF_DIR, exist_ok=True)

    # 1. quad_indexed.gltf: parent T [1,2,3] S [2,2,2], child R 90 deg about +y.
    b, attrs, ind = basic_quad()
    s = math.sin(math.pi / 4)
    nodes = [{"name": "parent", "translation": [1.0, 2.0, 3.0], "scale": [2.0, 2.0, 2.0], "children": [1]},
             {"name": "child", "rotation": [0.0, s, 0.0, s], "mesh": 0}]
    g = simple_gltf(b, attrs, ind, nodes=nodes)
    path = os.path.join(GLTF_DIR, "quad_indexed.gltf")
    write_gltf(path, g)
    validate(path)
    world = world_matrices(g)[1]
    p, n, _, idx = unit_quad()
    wp = [(world @ np.append(q, 1))[:3] for q in p]
    nmat = np.linalg.inv(world[:3, :3]).T
    wn = normalize(nmat @ n[0])
    check(np.allclose(wp, [[1, 2, 3], [1, 2, 1], [1, 4, 1], [1, 4, 3]]), "quad_indexed world positions")

    # 2. quad_nonindexed.gltf: 6 vertices, POSITION only, node matrix.
    b = Builder()
    p6 = p[idx]
    attrs = {"POSITION": b.floats(p6, "VEC3", bounds=True)}
    # Column-major: rotation -90 deg about +x (the quad's +z normal becomes +y), then translate (0, 1, 0).
    mat = [1, 0, 0, 0,
           0, 0, -1, 0,
           0, 1, 0, 0,
           0, 1, 0, 1]
    g2 = simple_gltf(b, attrs, None, nodes=[{"name": "quad", "matrix": mat, "mesh": 0}])
    path = os.path.join(GLTF_DIR, "quad_nonindexed.gltf")
    write_gltf(path, g2)
    validate(path)
    world2 = world_matrices(g2)[0]
    wp2 = [(world2 @ np.append(q, 1))[:3] for q in p6]
    e0, e1 = wp2[1] - wp2[0], wp2[2] - wp2[0]
    wn2 = normalize(np.cross(e0, e1))
    check(np.allclose(wn2, [0, 1, 0]), "quad_nonindexed computed normal")

    def clean(v):
        return [round(float(x), 12) + 0.0 for x in v]

    expected = {
        "file": "quad_indexed.gltf",
        "tolerance": 1e-5,
        "positions": [clean(q) for q in wp],
        "normal": clean(wn),
        "indices": [int(i) for i in idx],
        "nonindexed": {"file": "quad_nonindexed.gltf", "positions": [clean(q) for q in wp2],
                       "normal": clean(wn2)},
    }
    write_text(os.path.join(GLTF_DIR, "quad_expected.json"), pretty(expected) + "\n")

    # 3. textures: NPOT PNG (REPEAT and CLAMP_TO_EDGE), JPEG.
    rows = [[npot_texel(x, y) for x in range(NPOT_W)] for y in range(NPOT_H)]
    flat = [c for row in rows for c in row]
    check(len(set(flat)) == NPOT_W * NPOT_H, "npot texels distinct")
    write_bytes(os.path.join(GLTF_DIR, "npot.png"), png_bytes(NPOT_W, NPOT_H, rows))
    for name, wrap in (("npot_repeat.gltf", REPEAT), ("npot_clamp.gltf", CLAMP_TO_EDGE)):
        path = os.path.join(GLTF_DIR, name)
        write_gltf(path, textured_quad({"uri": "npot.png"}, wrap, 2.0))
        validate(path)

    from PIL import Image
    import io
    im = Image.new("RGB", (8, 8))
    im.putdata([((x * 255) // 7, (y * 255) // 7, 255 if (x // 4 + y // 4) % 2 else 64)
                for y in range(8) for x in range(8)])
    buf = io.BytesIO()
    im.save(buf, format="JPEG", quality=90, subsampling=0, optimize=False)
    jpg = buf.getvalue()
    check(jpg[:3] == b"\xff\xd8\xff", "JPEG magic")
    write_bytes(os.path.join(GLTF_DIR, "tiny.jpg"), jpg)
    path = os.path.join(GLTF_DIR, "jpeg.gltf")
    write_gltf(path, textured_quad({"uri": "tiny.jpg", "mimeType": "image/jpeg"}, REPEAT, 1.0, LINEAR))
    validate(path)

    # 4. bad inputs.
    # bad_accessor_range: POSITION (the only attribute) count 5, its bufferView holds 4 (48 bytes).
    b = Builder()
    p, _, _, idx = unit_quad()
    attrs = {"POSITION": b.floats(p, "VEC3", bounds=True)}
    g = simple_gltf(b, attrs, b.indices(idx, USHORT))
    g["accessors"][attrs["POSITION"]]["count"] = 5
    path = os.path.join(GLTF_DIR, "bad_accessor_range.gltf")
    write_gltf(path, g)
    notes[path] = expect_invalid(path, "needs 60 bytes of bufferView 0, which has 48")

    # bad_view_past_buffer: the index view (offset 96, 12 bytes) grows to 16 bytes in a 108-byte buffer.
    b, attrs, ind = basic_quad(with_uv=False)
    g = simple_gltf(b, attrs, ind)
    iv = g["bufferViews"][g["accessors"][ind]["bufferView"]]
    check(iv["byteOffset"] + iv["byteLength"] == g["buffers"][0]["byteLength"], "index view ends the buffer")
    iv["byteLength"] += 4
    path = os.path.join(GLTF_DIR, "bad_view_past_buffer.gltf")
    write_gltf(path, g)
    notes[path] = expect_invalid(path, "past its buffer")

    # missing_bin: buffer uri missing.bin (never written).
    b, attrs, ind = basic_quad(with_uv=False)
    g = simple_gltf(b, attrs, ind)
    g["buffers"][0]["uri"] = "missing.bin"
    path = os.path.join(GLTF_DIR, "missing_bin.gltf")
    write_gltf(path, g)
    check(not os.path.exists(os.path.join(GLTF_DIR, "missing.bin")), "missing.bin exists")
    notes[path] = expect_invalid(path, "missing file missing.bin")

    # missing_image: image uri missing.png (never written).
    path = os.path.join(GLTF_DIR, "missing_image.gltf")
    write_gltf(path, textured_quad({"uri": "missing.png"}, REPEAT, 1.0, LINEAR))
    check(not os.path.exists(os.path.join(GLTF_DIR, "missing.png")), "missing.png exists")
    notes[path] = expect_invalid(path, "missing file missing.png")

    # bad_index: index 7 with 4 vertices.
    b = Builder()
    p, n, t, idx = unit_quad()
    attrs = {"POSITION": b.floats(p, "VEC3", bounds=True), "NORMAL": b.floats(n, "VEC3")}
    bad_idx = idx.copy()
    bad_idx[4] = 7
    g = simple_gltf(b, attrs, b.indices(bad_idx, USHORT))
    path = os.path.join(GLTF_DIR, "bad_index.gltf")
    write_gltf(path, g)
    notes[path] = expect_invalid(path, "index 7 past 4 vertices")

    # nan_position: vertex 2's y is a quiet NaN (0x7fc00000); min/max over the finite values.
    b = Builder()
    p, n, t, idx = unit_quad()
    pn = p.astype(np.float32)
    pn[2, 1] = np.nan
    pv = b.view(pn.astype("<f4").tobytes(), ARRAY_BUFFER)
    pa = b.accessor(pv, FLOAT, 4, "VEC3", mn=[float(x) for x in p.min(axis=0)],
                    mx=[float(x) for x in p.max(axis=0)])
    g = simple_gltf(b, {"POSITION": pa, "NORMAL": b.floats(n, "VEC3")}, b.indices(idx, USHORT))
    path = os.path.join(GLTF_DIR, "nan_position.gltf")
    write_gltf(path, g)
    raw = base64.b64decode(g["buffers"][0]["uri"].split(",", 1)[1])
    check(raw[2 * 12 + 4:2 * 12 + 8] == b"\x00\x00\xc0\x7f", "NaN bytes at buffer offset 28")
    notes[path] = expect_invalid(path, "non-finite POSITION")

    # skinned: JOINTS_0 / WEIGHTS_0, a skin on the mesh's node, one joint.
    b, attrs, ind = basic_quad(with_uv=False)
    attrs["JOINTS_0"] = b.accessor(b.view(bytes(16), ARRAY_BUFFER), UBYTE, 4, "VEC4")
    attrs["WEIGHTS_0"] = b.floats(np.tile([1.0, 0, 0, 0], (4, 1)), "VEC4")
    ibm = b.floats(np.eye(4).reshape(1, 16), "MAT4", target=None)
    g = simple_gltf(b, attrs, ind, nodes=[{"name": "skinned_quad", "mesh": 0, "skin": 0},
                                          {"name": "joint", "translation": [0, 0.5, 0]}],
                    extra={"skins": [{"joints": [1], "inverseBindMatrices": ibm}]})
    g["scenes"][0]["nodes"] = [0, 1]
    path = os.path.join(GLTF_DIR, "skinned.gltf")
    write_gltf(path, g)
    notes[path] = expect_invalid(path, "skins are not supported")

    # morph: one POSITION target and mesh weights.
    b, attrs, ind = basic_quad(with_uv=False)
    disp = np.tile([0.0, 0.0, 0.25], (4, 1))
    tgt = b.floats(disp, "VEC3", bounds=True)
    g = simple_gltf(b, attrs, ind)
    g["meshes"][0]["primitives"][0]["targets"] = [{"POSITION": tgt}]
    g["meshes"][0]["weights"] = [0.5]
    path = os.path.join(GLTF_DIR, "morph.gltf")
    write_gltf(path, g)
    notes[path] = expect_invalid(path, "morph targets are not supported")

    # required_ext / optional_ext: a made-up material extension.
    for name, required in (("required_ext.gltf", True), ("optional_ext.gltf", False)):
        b, attrs, ind = basic_quad(with_uv=False)
        extra = {"extensionsUsed": ["KHR_materials_made_up"],
                 "materials": [{"name": "made_up", "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.6, 0.3, 1]},
                                "extensions": {"KHR_materials_made_up": {"madeUpFactor": 0.5}}}]}
        if required:
            extra["extensionsRequired"] = ["KHR_materials_made_up"]
        g = simple_gltf(b, attrs, ind, material=0, extra=extra)
        path = os.path.join(GLTF_DIR, name)
        write_gltf(path, g)
        if required:
            notes[path] = expect_invalid(path, "required extension KHR_materials_made_up not supported")
        else:
            _, _, warns = validate(path)
            check(warns == ["optional extension KHR_materials_made_up ignored"], "optional_ext warnings")
            notes[path] = "loads; warning: " + warns[0]

    # light_range: two point lights with a range over the square: it loads,
    # with one warning that the range is not applied.
    b, attrs, ind = basic_quad(with_uv=False)
    lights = [{"name": "near", "type": "point", "color": [1, 1, 1], "intensity": 2.0, "range": 3.0},
              {"name": "far", "type": "point", "color": [1, 1, 1], "intensity": 1.0, "range": 5.0}]
    nodes = [{"name": "quad", "mesh": 0, "children": [1, 2]},
             {"name": "near_light", "translation": [0.5, 0.5, 1.0], "extensions": {"KHR_lights_punctual": {"light": 0}}},
             {"name": "far_light", "translation": [0.2, 0.8, 2.0], "extensions": {"KHR_lights_punctual": {"light": 1}}}]
    g = simple_gltf(b, attrs, ind, nodes=nodes,
                    extra={"extensionsUsed": ["KHR_lights_punctual"], "extensions": {"KHR_lights_punctual": {"lights": lights}}})
    path = os.path.join(GLTF_DIR, "light_range.gltf")
    write_gltf(path, g)
    validate(path)
    notes[path] = "loads; 2 lights with a range: one warning that it is not applied"

    # lines: the only primitive is LINES (mode 1), a valid file with nothing to fill.
    b = Builder()
    p, _, _, _ = unit_quad()
    g = simple_gltf(b, {"POSITION": b.floats(p, "VEC3", bounds=True)},
                    b.indices([0, 1, 1, 2, 2, 3, 3, 0], USHORT), mode=LINES)
    path = os.path.join(GLTF_DIR, "lines.gltf")
    write_gltf(path, g)
    notes[path] = expect_invalid(path, "no triangles to draw")

    # random.glb: 4096 bytes of SHA-256 in counter mode (seed "lucent random.glb").
    rnd = b"".join(hashlib.sha256(b"lucent random.glb %d" % i).digest() for i in range(128))
    check(len(rnd) == 4096 and rnd[:4] != b"glTF", "random bytes")
    write_bytes(os.path.join(GLTF_DIR, "random.glb"), rnd)
    notes[os.path.join(GLTF_DIR, "random.glb")] = "first bytes %s (no glTF magic)" % rnd[:4].hex()

    # truncated.glb: Box.glb's first half.
    box = open(os.path.join(SAMPLES, "Box.glb"), "rb").read()
    half = box[:len(box) // 2]
    write_bytes(os.path.join(GLTF_DIR, "truncated.glb"), half)
    declared = struct.unpack_from("<I", half, 8)[0]
    jlen = struct.unpack_from("<I", half, 12)[0]
    check(declared == len(box) and 20 + jlen > len(half), "truncation cuts into the JSON chunk")
    notes[os.path.join(GLTF_DIR, "truncated.glb")] = (
        "%d of %d bytes; the header still says %d; the JSON chunk (%d bytes from offset 20) is cut" % (
            len(half), len(box), declared, jlen))

    # bad_draco.glb: 64 bytes of 0xFF in the middle of Box_Draco.glb's Draco bufferView.
    src = open(os.path.join(SAMPLES, "Box_Draco.glb"), "rb").read()
    g, binc = parse_glb(src)
    ext = g["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]
    v = g["bufferViews"][ext["bufferView"]]
    check(v["byteLength"] >= 64 + 16, "Draco view long enough")
    jl = struct.unpack_from("<I", src, 12)[0]
    bin_start = 20 + jl + 8
    view_start = bin_start + v.get("byteOffset", 0)
    at = view_start + (v["byteLength"] - 64) // 2
    bad = bytearray(src)
    bad[at:at + 64] = b"\xff" * 64
    write_bytes(os.path.join(GLTF_DIR, "bad_draco.glb"), bytes(bad))
    with tempfile.TemporaryDirectory() as tmp:
        good_drc = src[view_start:view_start + v["byteLength"]]
        ok, _ = draco_decode(good_drc, tmp, "box_good")
        check(ok is not None, "the untouched Box_Draco stream decodes")
        broken, msg = draco_decode(bytes(bad[view_start:view_start + v["byteLength"]]), tmp, "box_bad")
        check(broken is None, "draco_decoder decoded the corrupted stream")
    parse_glb(bytes(bad))  # the container itself is still well formed
    notes[os.path.join(GLTF_DIR, "bad_draco.glb")] = (
        "file bytes %d..%d (view bytes %d..%d of %d, BIN chunk data at file offset %d); draco_decoder: %s" % (
            at, at + 63, at - view_start, at - view_start + 63, v["byteLength"], bin_start, msg))

    # the valid files load and their Draco/warning state is as documented
    for name in ("quad_indexed.gltf", "quad_nonindexed.gltf", "npot_repeat.gltf", "npot_clamp.gltf",
                 "jpeg.gltf", "optional_ext.gltf"):
        validate(os.path.join(GLTF_DIR, name))
    return notes


# ----------------------------------------------------------------------------
# C. Draco test inputs

def make_draco_tests(tmp):
    notes = {}
    os.makedirs(DRACO_DIR, exist_ok=True)
    src_path = os.path.join(SAMPLES, "test_nm.obj.sequential.cl3.2.2.drc")
    src = open(src_path, "rb").read()
    lay = draco_sequential_layout(src)
    # test_nm.obj.sequential.cl3.2.2.drc: num_faces 170 = aa 01 at offset 11..12,
    # num_points 97 = 61 at offset 13, raw uint8 indices from offset 15.
    check((lay["faces_at"], lay["num_faces"], lay["points_at"], lay["num_points"], lay["indices_at"]) ==
          (11, 170, 13, 97, 15), "test_nm sequential layout %s" % {k: lay[k] for k in (
              "faces_at", "num_faces", "points_at", "num_points")})
    check(src[11:14] == b"\xaa\x01\x61" and src[14] == 1, "test_nm count bytes")
    huge = 1 << 31
    # huge_count.drc: both varints (bytes 11..13) become 2^31 = 80 80 80 80 08 each;
    # everything after them (connectivity method byte, indices, attributes) is kept, 7 bytes later.
    out = src[:11] + varint(huge) + varint(huge) + src[14:]
    check(varint(huge) == b"\x80\x80\x80\x80\x08", "varint(2^31)")
    lay2 = draco_header(out)
    check(lay2["version"] == (2, 2) and lay2["method"] == 0, "huge_count header")
    f, pos = read_varint(out, 11)
    pnt, pos = read_varint(out, pos)
    check(f == huge and pnt == huge and pos == 21 and out[21] == 1, "huge_count counts")
    write_bytes(os.path.join(DRACO_DIR, "huge_count.drc"), out)
    r = run([DRACO_DECODER, "-i", os.path.join(DRACO_DIR, "huge_count.drc"), "-o", os.path.join(tmp, "h.ply")],
            preexec_fn=limit_memory)
    check(r.returncode != 0, "draco_decoder accepted huge_count.drc")
    notes["huge_count.drc"] = r.stdout.decode(errors="replace").strip()

    # nan.drc: two triangles, vertex 3's x is NaN, positions not quantized (-qp 0).
    pts = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 1.0, 0.0), (float("nan"), 1.0, 0.0)]
    faces = [(0, 1, 2), (0, 2, 3)]
    ply = (b"ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
           b"property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n" +
           b"".join(struct.pack("<3f", *p) for p in pts) + b"".join(struct.pack("<B3i", 3, *f) for f in faces))
    ply_path = os.path.join(tmp, "nan.ply")
    with open(ply_path, "wb") as fh:
        fh.write(ply)
    nan_path = os.path.join(DRACO_DIR, "nan.drc")
    r = run([DRACO_ENCODER, "-i", ply_path, "-o", os.path.join(tmp, "nan.drc"), "-qp", "0", "-cl", "0"])
    check(r.returncode == 0, "draco_encoder -qp 0 refused the NaN mesh: " + r.stdout.decode(errors="replace"))
    drc = open(os.path.join(tmp, "nan.drc"), "rb").read()
    write_bytes(nan_path, drc)
    decoded, msg = draco_decode(drc, tmp, "nan_check")
    check(decoded is not None, "draco_decoder refused nan.drc: " + msg)
    props, verts, dfaces = decoded
    check(int(np.isnan(verts).sum()) == 1 and len(verts) == 4 and len(dfaces) == 2, "nan.drc decodes with one NaN")
    lay4 = draco_sequential_layout(drc)
    notes["nan.drc"] = "%d bytes, sequential, %d faces, %d points, float32 positions raw from offset %d" % (
        len(drc), lay4["num_faces"], lay4["num_points"], lay4["data_at"])
    return notes


def limit_memory():
    lim = 2 << 30
    resource.setrlimit(resource.RLIMIT_AS, (lim, lim))


# ----------------------------------------------------------------------------
# READMEs

GLTF_README = """\
# glTF loader test inputs

Made by `tools/make_gltf_assets.py` (run it again to rebuild them; do not
edit by hand). `.gltf` files embed their buffer as a base64 `data:` URI
unless the test is about an external file. "Refuse" means: no scene, an
input error (exit 3) naming the file, the JSON place and the problem; never
a crash, never a huge allocation.

## Accept

- `quad_indexed.gltf`: unit square (0,0,0)-(1,1,0), two triangles, UNSIGNED_SHORT
  indices, NORMAL (+z) and TEXCOORD_0; node "child" (rotation 90 degrees about +y,
  quaternion [0, 0.7071, 0, 0.7071]) under node "parent" (translation [1,2,3],
  scale [2,2,2]). World positions in accessor order, the world normal and the
  indices are in `quad_expected.json` (positions (1,2,3) (1,2,1) (1,4,1) (1,4,3),
  normal +x; tolerance 1e-5).
- `quad_nonindexed.gltf`: the same square as 6 non-indexed vertices, POSITION
  only (the loader must compute flat normals), node "matrix" (column-major:
  rotation -90 degrees about +x, then translation (0,1,0)); expected positions
  and the computed normal (+y) under `nonindexed` in `quad_expected.json`.
- `quad_expected.json`: the expectations above.
- `npot.png`: 3 x 5 RGBA8, every texel distinct: texel (x, y), y from the top
  row, is (R, G, B, A) = ([0, 127, 255][x], [0, 63, 126, 189, 255][y],
  255 - 40x - 20y, 255).
- `npot_repeat.gltf`: the square textured with `npot.png` (external uri),
  texcoords 0..2, sampler NEAREST/NEAREST, wrapS = wrapT = 10497 REPEAT: GLES2
  cannot repeat a non-power-of-two texture, so the loader must resample it to
  a power of two (or otherwise keep REPEAT's look), not refuse it.
- `npot_clamp.gltf`: the same with wrapS = wrapT = 33071 CLAMP_TO_EDGE: may stay
  3 x 5 (GLES2 core allows NPOT with clamp on both axes and no mipmaps).
- `tiny.jpg`: 8 x 8 baseline JPEG (RGB, quality 90, 4:4:4) written with PIL
  (python3-pil 9.4): red ramps along x, green down y, blue in 4 x 4 checks.
- `jpeg.gltf`: the square textured with `tiny.jpg` (uri, mimeType image/jpeg),
  LINEAR, REPEAT.
- `light_range.gltf`: the square (+z normal) under two KHR_lights_punctual point
  lights that set `range` (3 and 5): lucent's lights fall off without a window,
  so it must load with its two lights and one warning that range is not applied.
- `optional_ext.gltf`: valid; a material carries the made-up extension
  `KHR_materials_made_up`, listed in extensionsUsed only (not required): it
  must load, with one warning that the extension is ignored.

## Refuse

- `bad_accessor_range.gltf`: POSITION (the only attribute) accessor count 5,
  its bufferView holds 4 vertices (48 bytes; 5 need 60): reading it would run
  past the view (into the index bytes that follow it in the buffer).
- `bad_view_past_buffer.gltf`: the index bufferView (byteOffset 96) has
  byteLength 16 in a buffer of byteLength 108 (96 + 16 = 112 > 108); the
  accessor itself (6 indices, 12 bytes) lies inside the view.
- `missing_bin.gltf`: buffer uri `missing.bin`, which does not exist.
- `missing_image.gltf`: a material's base colour texture has image uri
  `missing.png`, which does not exist (a texture that cannot be read is an
  error, not a silent white).
- `bad_index.gltf`: indices 0 1 2 0 7 3 with 4 vertices: index 7 is past the
  vertex count.
- `nan_position.gltf`: POSITION of vertex 2 has y = NaN (0x7fc00000 at buffer
  offset 28); min/max are over the finite values. Non-finite geometry is refused.
- `skinned.gltf`: mesh with JOINTS_0 (UNSIGNED_BYTE VEC4) and WEIGHTS_0 and a
  skin (one joint, inverseBindMatrices) on its node: skinning is not supported,
  and drawing the bind pose would be silently wrong.
- `morph.gltf`: the primitive has `targets` (one POSITION target) and the mesh
  `weights` [0.5]: morph targets are not supported (the default weights would
  move the vertices).
- `required_ext.gltf`: extensionsRequired and extensionsUsed
  ["KHR_materials_made_up"]: a required extension the loader does not know.
- `lines.gltf`: valid glTF whose only primitive is mode 1 (LINES): nothing this
  renderer can draw as surfaces, so no surfaces; refused (a glTF surface entry
  that expands to nothing).
- `random.glb`: 4096 pseudo-random bytes (SHA-256 counter mode, fixed seed),
  no glTF magic.
- `truncated.glb`: the first 832 of the 1664 bytes of the Box.glb sample; the
  GLB header still claims 1664 bytes and the JSON chunk (988 bytes) is cut.
- `bad_draco.glb`: Box_Draco.glb (sequential Draco, 152-byte bufferView) with
  the 64 bytes in the middle of the Draco bufferView (view bytes 44..107) set to
  0xFF; the GLB container and JSON are intact, libdraco fails ("Failed to
  decode point attributes").
"""

DRACO_README = """\
# Draco loader test inputs

Made by `tools/make_gltf_assets.py` (do not edit by hand). Both must be
refused with an input error (exit 3) and without a large allocation.

- `huge_count.drc`: `test_nm.obj.sequential.cl3.2.2.drc` (Draco 2.2,
  sequential mesh, raw uint8 indices) with its two header varints at byte
  offset 11 (num_faces 170 = `aa 01`, num_points 97 = `61`) replaced by 2^31
  each (`80 80 80 80 08`, so both end at offset 21, where the connectivity
  method byte 1 still is; the rest of the file is unchanged, 7 bytes later).
  libdraco 1.5.5 refuses it by itself, cheaply (draco_decoder: "Failed to
  decode geometry data", about 5 MB peak under a 2 GiB limit): its sequential
  DecodeConnectivity rejects num_faces > (2^32 - 1) / 3, num_faces > remaining
  bytes / 3 and num_points > 3 * num_faces before allocating. The loader must
  not size anything from these counts before that, and with its own limits
  (DecodeLimits, 2^24 vertices and triangles) it may refuse it first.
- `nan.drc`: two triangles whose vertex 3 has x = NaN, positions not
  quantized (`draco_encoder -qp 0 -cl 0`; the quantizing encoder crashes on a
  NaN). libdraco decodes it with the NaN intact; the loader must refuse
  non-finite positions.

Header layout (format 2.2): "DRACO", major, minor, encoder type (1 mesh),
method (0 sequential, 1 edgebreaker), uint16 flags; sequential meshes then
have num_faces and num_points as LEB128 varints and a connectivity method
byte. See the docstring of tools/make_gltf_assets.py.
"""


def main():
    for tool in (DRACO_ENCODER, DRACO_DECODER):
        if not os.access(tool, os.X_OK):
            fail(tool + " is missing (Debian package draco)")
    for f in ("Box.glb", "Box_Draco.glb", "test_nm.obj.sequential.cl3.2.2.drc"):
        if not os.path.isfile(os.path.join(SAMPLES, f)):
            fail("sample %s not found in %s" % (f, SAMPLES))
    with tempfile.TemporaryDirectory(prefix="lucent-gltf-") as tmp:
        room = make_room(tmp)
        gnotes = make_gltf_tests()
        dnotes = make_draco_tests(tmp)
    write_text(os.path.join(GLTF_DIR, "README.md"), GLTF_README)
    write_text(os.path.join(DRACO_DIR, "README.md"), DRACO_README)

    print("room: %d bytes; Draco sphere %d bytes, %d points, %d faces, unique ids %s" % (
        room["glb_bytes"], room["draco"]["bytes"], room["draco"]["points"], room["draco"]["faces"],
        room["draco"]["ids"]))
    for L in room["lights"]:
        print("  light", json.dumps(L))
    for path, note in sorted(gnotes.items()):
        print("  %s: %s" % (rel(path), note))
    for name, note in sorted(dnotes.items()):
        print("  tests/data/draco/%s: %s" % (name, note))
    for path in sorted(set(written)):
        print("wrote %s (%d bytes)" % (rel(path), os.path.getsize(path)))


if __name__ == "__main__":
    main()
