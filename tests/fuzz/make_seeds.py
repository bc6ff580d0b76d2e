#!/usr/bin/env python3
"""Writes the hand-made seed corpora of tests/fuzz/corpus/ (committed; rerun only to regenerate).

Real inputs are kept small so libFuzzer mutates them quickly: image seeds are 16 x 16 crops of the example
maps, YAML seeds are the example maps' own files, the .bt seeds are minimal but well-formed OctoMap streams,
and the request seeds follow examples/requests and the schemas. Python standard library only."""
import json
import pathlib
import struct
import zlib

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
MAPS = ROOT / "examples" / "maps"
CORPUS = HERE / "corpus"


def put(harness, name, data):
    d = CORPUS / harness
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data if isinstance(data, bytes) else data.encode())


def read_pgm(path):
    """(width, height, maxval, pixel bytes) of a binary P5 PGM with optional comments."""
    raw = path.read_bytes()
    fields, i = [], 2
    while len(fields) < 3:
        while raw[i:i + 1].isspace():
            i += 1
        if raw[i:i + 1] == b"#":
            i = raw.index(b"\n", i) + 1
            continue
        j = i
        while not raw[j:j + 1].isspace():
            j += 1
        fields.append(int(raw[i:j]))
        i = j
    return fields[0], fields[1], fields[2], raw[i + 1:]


def crop(path, x0, y0, n=16):
    w, _, _, px = read_pgm(path)
    return bytes(px[(y0 + r) * w + x0 + c] for r in range(n) for c in range(n))


def pgm(w, h, px):
    return b"P5\n%d %d\n255\n" % (w, h) + bytes(px)


def png(w, h, px, colour_type=0, bit_depth=8, channels=1):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
    row = w * channels * (bit_depth // 8)
    raw = b"".join(b"\0" + bytes(px[r * row:(r + 1) * row]) for r in range(h))
    ihdr = struct.pack(">IIBBBBB", w, h, bit_depth, colour_type, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def small_weights():
    def layer(out, inp, act, k):
        return {"weight": [[round(((r * 7 + c * 3 + k) % 11 - 5) / 10, 2) for c in range(inp)] for r in range(out)],
                "bias": [round((r % 5 - 2) / 10, 2) for r in range(out)], "activation": act}
    return {"version": 1, "observation": "robot_frame_pose_sincos", "input_mean": [0.5, 0, 0, 0],
            "input_scale": [1, 1, 1, 1], "action_turns": [-0.7853981633974483, 0, 0.7853981633974483],
            "step_length": 0.3, "time_step": 0.5,
            "layers": [layer(8, 4, "tanh", 1), layer(8, 8, "relu", 2), layer(3, 8, "identity", 3)],
            "metadata": {"trainer": "seed", "episodes": "0"}}


def bt(nodes, res=0.1, size=None):
    """An OctoMap .bt stream: header, then the node bytes (2 bytes a node: 2 bits a child, 01 occupied leaf,
    10 free leaf, 11 inner node whose own 2 bytes follow depth first)."""
    body = b"".join(nodes)
    n = size if size is not None else len(nodes) * 2
    return (b"# Octomap OcTree binary file\nid OcTree\nsize %d\nres %g\ndata\n" % (n, res)) + body


def main():
    # weights
    w = small_weights()
    put("fuzz_weights", "small.json", json.dumps(w))
    w1 = dict(w, observation="robot_frame_pose", input_mean=[0, 0, 0], input_scale=[1, 1, 1])
    w1["layers"] = [dict(w["layers"][0], weight=[r[:3] for r in w["layers"][0]["weight"]])] + w["layers"][1:]
    put("fuzz_weights", "pose3.json", json.dumps(w1, indent=1))
    put("fuzz_weights", "bad_shape.json", json.dumps(dict(w, layers=w["layers"][:1])))
    put("fuzz_weights", "non_finite.json", json.dumps(w).replace("0.5,", "1e999,", 1))
    put("fuzz_weights", "not_object.json", "[1, 2, 3]")

    # images: crops of the example maps, plus PNG colour types OpenCV and the loader treat differently
    tb = crop(MAPS / "turtlebot3_world.pgm", 180, 180)
    house = crop(MAPS / "aws_small_house.pgm", 240, 240)
    put("fuzz_map_image", "turtlebot3_crop.pgm", pgm(16, 16, tb))
    put("fuzz_map_image", "house_crop.pgm", pgm(16, 16, house))
    put("fuzz_map_image", "turtlebot3_crop.png", png(16, 16, tb))
    put("fuzz_map_image", "ascii.pgm", b"P2\n3 2\n255\n0 254 205\n254 254 0\n")
    put("fuzz_map_image", "grey_alpha.png", png(2, 2, [0, 255, 254, 0, 205, 255, 254, 255], 4, 8, 2))
    put("fuzz_map_image", "rgb.png", png(2, 2, [0, 0, 0, 254, 254, 254, 205, 205, 205, 10, 20, 30], 2, 8, 3))
    put("fuzz_map_image", "rgba.png", png(1, 2, [0, 0, 0, 255, 254, 254, 254, 0], 6, 8, 4))
    put("fuzz_map_image", "grey16.png", png(2, 1, [0, 0, 0xff, 0xfe], 0, 16, 1))

    # map_server YAML: the example files as they are (their image is not opened), and variants on m.pgm
    for y in sorted(MAPS.glob("*.yaml")):
        put("fuzz_map_yaml", y.name, y.read_bytes())
    put("fuzz_map_yaml", "local.yaml", "image: m.pgm\nresolution: 0.05\norigin: [-1.0, 2.5, 0.3]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    put("fuzz_map_yaml", "local_raw.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: raw\n"
        "negate: true\n")
    put("fuzz_map_yaml", "local_scale.yaml", "image: ./m.pgm\nresolution: 1e-2\norigin: [1, 2, 3]\nmode: scale\n")
    put("fuzz_map_yaml", "flow.yaml", "{image: m.pgm, resolution: .5, origin: [0, 0, 0], free_thresh: 0.1}\n")

    # OctoMap .bt: a chain of inner nodes down to the 16th level with an occupied and a free leaf, a shallow
    # tree, and the example file's real header on a tiny body
    deep = [b"\x03\x00"] * 15 + [b"\x02\x40"]
    put("fuzz_octomap_bt", "deep.bt", bt(deep, 0.05, 18))
    put("fuzz_octomap_bt", "shallow.bt", bt([bytes([27, 0]), bytes([8, 0])], 0.2))
    hdr = (MAPS / "geb079.bt").read_bytes().split(b"data\n", 1)[0] + b"data\n"
    put("fuzz_octomap_bt", "geb079_header.bt", hdr + b"".join(deep))

    # plan requests
    hist = [{"t": 10.0 + 0.5 * i, "x": 1.0 + 0.3 * i, "y": 0.0, "theta": 0.0} for i in range(4)]
    base = {"robot": {"x": 0, "y": 0, "theta": 0}, "human": {"history": hist}}
    put("fuzz_plan_request", "minimal.json", json.dumps(base))
    put("fuzz_plan_request", "map.json", json.dumps(dict(base, map={"id": "turtlebot3_world"},
        robot={"x": -2.0, "y": -0.5, "theta": 0.0})))
    put("fuzz_plan_request", "options.json", json.dumps(dict(base, options={
        "method": "mcts", "expansions": 50, "deadline_ms": 50, "depth": 4, "exploration": 2.0,
        "time_step": 0.4, "step_length": 0.25, "predictor": "ctrv", "robot_radius": 0.2, "safety_margin": 0.1, "tree": "path",
        "seed": 42})))
    put("fuzz_plan_request", "drl_none.json", json.dumps(dict(base, options={"method": "drl", "tree": "none"})))
    put("fuzz_plan_request", "prediction.json", json.dumps({
        "robot": {"x": 0, "y": 0, "theta": 1.0}, "human": {"history": hist[:1], "prediction": [
            {"t": 0.5 * k, "x": 1.0 + 0.2 * k, "y": 0.1 * k, "theta": 0.3} for k in range(7)]}}))
    put("fuzz_plan_request", "huge_numbers.json", json.dumps(dict(base, robot={"x": 1e300, "y": -1e300,
        "theta": 1e10})))
    put("fuzz_plan_request", "not_increasing.json", json.dumps(dict(base, human={"history": hist[::-1]})))
    put("fuzz_plan_request", "overflow.json", '{"robot":{"x":1e999,"y":0,"theta":0},"human":{"history":[]}}')

    # map uploads (first byte: 0 JSON grid, 1 PNG, 2 PGM, 3 .bt; +4 replaces the base map)
    grid = {"resolution": 0.1, "width": 4, "height": 3, "origin": {"x": -0.2, "y": 0.0, "theta": 0.0},
            "data": [0, 0, 100, -1, 0, 50, 100, 0, 0, 0, 0, 0]}
    put("fuzz_map_upload", "grid.json", b"\x00" + json.dumps(grid).encode())
    put("fuzz_map_upload", "grid_base.json", b"\x04" + json.dumps(dict(grid, resolution=0.05)).encode())
    put("fuzz_map_upload", "grid_bad_len.json", b"\x04" + json.dumps(dict(grid, width=5)).encode())
    put("fuzz_map_upload", "crop.png", b"\x01" + png(16, 16, tb))
    put("fuzz_map_upload", "crop.pgm", b"\x06" + pgm(16, 16, house))
    put("fuzz_map_upload", "deep.bt", b"\x03" + bt(deep, 0.05, 18))
    put("fuzz_map_upload", "truncated.bt", b"\x07" + bt(deep[:4], 0.05, 18))


if __name__ == "__main__":
    main()
