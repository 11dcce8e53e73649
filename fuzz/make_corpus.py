#!/usr/bin/env python3
"""Writes the committed seed corpus under fuzz/corpus/<target>/ (small valid and broken
inputs, plus the first lines of the real bunny files with their counts cut down).
Run from fuzz/: python3 make_corpus.py"""
import os, struct

def put(target, name, data):
    d = os.path.join("corpus", target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)

XYZ3 = "property float x\nproperty float y\nproperty float z\n"
# --- PLY ascii
put("ply_ascii", "tiny", "ply\nformat ascii 1.0\nelement vertex 2\n" + XYZ3 + "end_header\n1 2 3\n4 5 6\n")
put("ply_ascii", "normals_crlf", "ply\r\nformat ascii 1.0\r\nelement vertex 1\r\n" + XYZ3.replace("\n", "\r\n")
    + "property float nx\r\nproperty float ny\r\nproperty float nz\r\nend_header\r\n1 2 3 0 0 1\r\n")
put("ply_ascii", "faces_before", "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
    "element vertex 3\n" + XYZ3 + "end_header\n3 0 1 2\n0 0 0\n1 0 0\n0 1 0\n")
put("ply_ascii", "bun_zipper_head", "ply\nformat ascii 1.0\ncomment zipper output\nelement vertex 2\n" + XYZ3
    + "property float confidence\nproperty float intensity\nelement face 1\nproperty list uchar int vertex_indices\n"
    "end_header\n-0.0378297 0.12794 0.00447467 0.850855 0.5 \n-0.0447794 0.128887 0.00190497 0.900159 0.5 \n3 0 1 0\n")
put("ply_ascii", "bun000_head", "ply\nformat ascii 1.0\nobj_info is_cyberware_data 1\nobj_info num_cols 512\n"
    "element vertex 2\n" + XYZ3 + "element range_grid 4\nproperty list uchar int vertex_indices\nend_header\n"
    "-0.06325 0.0359793 -0.0420873\n-0.06275 0.0360343 -0.0425949\n1 0\n0\n1 1\n0\n")
put("ply_ascii", "truncated", "ply\nformat ascii 1.0\nelement vertex 3\n" + XYZ3 + "end_header\n1 2 3\n4 5")
put("ply_ascii", "header_only", "ply\nformat ascii 1.0\nelement vertex 0\n" + XYZ3 + "end_header\n")
put("ply_ascii", "absurd_count", "ply\nformat ascii 1.0\nelement vertex 1000000000000\n" + XYZ3 + "end_header\n1 2 3\n")
put("ply_ascii", "nan", "ply\nformat ascii 1.0\nelement vertex 1\n" + XYZ3 + "end_header\nnan inf 3\n")
put("ply_ascii", "bad_type", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n1\n")

# --- PLY binary
def ply_bin(endian, count, props, rows, extra=""):
    fmt = "binary_little_endian" if endian == "<" else "binary_big_endian"
    h = f"ply\nformat {fmt} 1.0\n{extra}element vertex {count}\n" + "".join(f"property {t} {n}\n" for t, n in props) + "end_header\n"
    codes = {"float": "f", "double": "d", "uchar": "B", "short": "h", "int": "i", "ushort": "H"}
    body = b"".join(struct.pack(endian + "".join(codes[t] for t, _ in props), *r) for r in rows)
    return h.encode() + body
P3 = [("float", "x"), ("float", "y"), ("float", "z")]
put("ply_binary", "le_float", ply_bin("<", 2, P3, [(1, 2, 3), (4, 5, 6)]))
put("ply_binary", "be_double_normals", ply_bin(">", 1, [("double", "x"), ("double", "y"), ("double", "z"),
    ("float", "nx"), ("float", "ny"), ("float", "nz")], [(1, 2, 3, 0, 0, 1)]))
put("ply_binary", "le_truncated", ply_bin("<", 3, P3, [(1, 2, 3), (4, 5, 6)])[:-3])
put("ply_binary", "le_mixed_types", ply_bin("<", 2, [("uchar", "red"), ("short", "x"), ("int", "y"), ("ushort", "z")],
    [(255, -1, 7, 9), (0, 3, -4, 65535)]))
put("ply_binary", "list_before", b"ply\nformat binary_little_endian 1.0\nelement camera 1\nproperty list uchar int ids\n"
    b"element vertex 1\n" + XYZ3.encode() + b"end_header\n" + struct.pack("<Bii", 2, 7, 8) + struct.pack("<fff", 1, 2, 3))
put("ply_binary", "neg_list", b"ply\nformat binary_little_endian 1.0\nelement camera 1\nproperty list int int ids\n"
    b"element vertex 1\n" + XYZ3.encode() + b"end_header\n" + struct.pack("<i", -5) + struct.pack("<fff", 1, 2, 3))
put("ply_binary", "body_only_h0", b"\x00" + struct.pack("<9f", *range(9)))
put("ply_binary", "body_only_h2", b"\x02" + struct.pack("<Bii", 1, 9, 1) + struct.pack("<Bhih", 1, 2, 3, 4) + struct.pack("<i", 2) + b"\x00" * 8)
put("ply_binary", "inf_le", ply_bin("<", 1, P3, [(float("inf"), 0, 0)]))

# --- XYZ / CSV
put("xyz", "plain", "1 2 3\n4 5 6\n7 8 9\n")
put("xyz", "csv_header", "x,y,z,nx,ny,nz\n1,2,3,0,0,1\n4,5,6,0,1,0\n")
put("xyz", "pts", "2\n1 2 3 10 200 200 200\n4 5 6 11 10 10 10\n")
put("xyz", "comments_semicolon", "# scan\n// more\n1;2;3\n\n4;5;6\n")
put("xyz", "ragged", "1 2 3\n4 5\n")
put("xyz", "nan_inf", "1 2 3\nnan 1 1\n1 inf 1\n")
put("xyz", "non_utf8", b"1 2 3\n4 \xff 6\n")
put("xyz", "normals_guess", "1 2 3 0.6 0.8 0\n1 2 4 0 0 1\n")
put("xyz", "bom_crlf", b"\xef\xbb\xbfX Y Z\r\n1 2 3\r\n")

# --- PCD
PCD_HEAD = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
def pcd(fields, size, typ, count, points, data, body, width=None):
    w = points if width is None else width
    h = (PCD_HEAD + f"FIELDS {fields}\nSIZE {size}\nTYPE {typ}\nCOUNT {count}\nWIDTH {w}\nHEIGHT 1\n"
         f"VIEWPOINT 0 0 0 1 0 0 0\nPOINTS {points}\nDATA {data}\n")
    return h.encode() + (body.encode() if isinstance(body, str) else body)
put("pcd", "bun0_head", pcd("x y z normal_x normal_y normal_z curvature", "4 4 4 4 4 4 4", "F F F F F F F",
    "1 1 1 1 1 1 1", 2, "ascii", "0.0054215998 0.11349 0.040748999 -0.16884723 -0.45159745 -0.87609947 0.0030943851\n"
    "-0.0017447 0.11425 0.041273 0 0 1 0.1\n"))
put("pcd", "bun01_head_v5", "# .PCD v.5 - Point Cloud Data file format\nVERSION .5\nFIELDS x y z\nSIZE 4 4 4\n"
    "TYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n0.0054216 0.11349 0.040749\n-0.0017447 0.11425 0.041273\n")
put("pcd", "binary", pcd("x y z rgb", "4 4 4 4", "F F F U", "1 1 1 1", 2, "binary",
    struct.pack("<fffI", 1, 2, 3, 0xff0000) + struct.pack("<fffI", float("nan"), 0, 0, 0)))
put("pcd", "binary_truncated", pcd("x y z", "4 4 4", "F F F", "1 1 1", 3, "binary", struct.pack("<5f", 1, 2, 3, 4, 5)))
put("pcd", "count_array", pcd("x y z hist", "8 8 8 4", "F F F F", "1 1 1 3", 1, "ascii", "1 2 3 0.1 0.2 0.3\n"))
# binary_compressed: compressed size, uncompressed size, then LZF data (here a literal run)
raw = struct.pack("<3f", 1, 2, 3)  # field-major for 1 point: x, y, z
lzf = bytes([len(raw) - 1]) + raw
put("pcd", "compressed", pcd("x y z", "4 4 4", "F F F", "1 1 1", 1, "binary_compressed",
    struct.pack("<II", len(lzf), len(raw)) + lzf))
put("pcd", "compressed_lies", pcd("x y z", "4 4 4", "F F F", "1 1 1", 1, "binary_compressed",
    struct.pack("<II", 100, 4000000000) + lzf))
put("pcd", "absurd_points", pcd("x y z", "4 4 4", "F F F", "1 1 1", 10**15, "binary", struct.pack("<3f", 1, 2, 3)))
put("pcd", "width_mismatch", pcd("x y z", "4 4 4", "F F F", "1 1 1", 2, "ascii", "1 2 3\n4 5 6\n", width=7))

# --- OBJ
put("obj", "cube", "# blender\nmtllib a.mtl\no Cube\nv 1 1 1\nv -1 1 1\nv 1 -1 1 1.0\nv 0 0 0 1 0.5 0\nvn 0 0 1\nf 1 2 3\n")
put("obj", "bad_v", "v 1 2\nv a b c\n")
put("obj", "nan", "v nan 0 0\n")
put("obj", "non_utf8", b"v 1 2 3\n\xfe\xff\nv 4 5 6\n")
put("obj", "tabs_crlf", "v\t1\t2\t3\r\nvt 0 0\r\n")

# --- regressions (findings kept as seeds)
put("pcd", "regression_compressed_bomb", b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
    b"WIDTH 1000000000000000\nHEIGHT 1\nDATA binary_compressed\n\x01\0\0\0\x0c\0\0\0\0")

# --- synth: specs (mls_core::synth::from_spec_with)
for name, spec in [("sphere", "sphere"), ("sphere_n", "sphere:1000"), ("torus_n", "torus:5000"),
                   ("glass", "wine-glass:200"), ("u64_max", "sphere:18446744073709551615"),
                   ("huge", "can:99999999999999999999999"), ("too_few", "reducer:3"),
                   ("not_a_count", "glass:1e6"), ("unknown", "cube:100"), ("empty_count", "torus:")]:
    put("synth_spec", name, spec)
# --- .conf alignments (mls_core::read_conf_in_memory; the scans are fuzz/src/lib.rs's CONF_FILES)
put("conf", "identity", "camera 0 0 1 0 0 0 1\nbmesh a.ply 0 0 0 0 0 0 1\n")
put("conf", "every_format", "bmesh a.ply 0 0 0 0 0 0 1\nbmesh n.ply 1 2 3 0 0 0.7071067811865476 0.7071067811865476\n"
    "mesh p.xyz 0 0 0 0 0 0 1\nbmesh m.obj 0 0 0 0 0 0 1\nbmesh c.pcd 0 0 0 0 0 0 1\n")
put("conf", "repeated", "bmesh a.ply 0 0 0 0 0 0 1\n" * 50)
put("conf", "over_limit", "bmesh big.ply 0 0 0 0 0 0 1\n")
put("conf", "broken_scan", "bmesh bad.ply 0 0 0 0 0 0 1\n")
put("conf", "missing_and_nested", "bmesh gone.ply 0 0 0 0 0 0 1\nbmesh x.conf 0 0 0 0 0 0 1\n")
put("conf", "bad_quaternion", "# comment\nbmesh a.ply 0 0 0 1 1 0 0\n")
put("conf", "bad_numbers", "camera 0 0 0 0 0 x 1\nbmesh a.ply 0 0 1e400 0 0 0 1\n")
