"""Writes the large scene the desktop's frame rate is measured on.

    /usr/bin/python3 tests/bench/desktop_scene.py OUT_DIR [NODES] [FACES]

OUT_DIR/tree.swc: a 3D branching tree of NODES nodes (default 100 000):
trunks split into 2 or 3 children of decreasing length and radius, a joint
every 0.45 units. OUT_DIR/torus.off: a closed torus of about FACES triangles
(default 1 000 000) through the lower crown. Deterministic (fixed seed).
"""
import math
import os
import random
import sys


def norm(v):
    length = math.sqrt(sum(c * c for c in v))
    return [c / length for c in v]


def write_tree(path, n):
    rng = random.Random(7)
    nodes = []  # (x, y, z, r, parent id or -1)

    def add(p, r, parent):
        nodes.append((p[0], p[1], p[2], r, parent))
        return len(nodes)  # 1-based SWC id

    root = add((0.0, 0.0, 0.0), 3.0, -1)
    queue = [(root, (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 60.0, 3.0)]
    while queue and len(nodes) < n:
        parent, p, d, length, r = queue.pop(0)
        steps = max(2, int(length / 0.45))
        cur, pos, dd = parent, list(p), list(d)
        for i in range(steps):
            dd = norm([c + rng.gauss(0, 0.08) for c in dd])
            pos = [pos[k] + dd[k] * length / steps for k in range(3)]
            cur = add(pos, r * (1 - 0.3 * i / steps), cur)
            if len(nodes) >= n:
                break
        if length < 0.9:
            continue
        for _ in range(rng.choice([2, 2, 3])):
            tilt, turn = rng.uniform(0.35, 0.8), rng.uniform(0, 2 * math.pi)
            ref = [1.0, 0.0, 0.0] if abs(dd[0]) < 0.9 else [0.0, 0.0, 1.0]
            u = norm([dd[1] * ref[2] - dd[2] * ref[1], dd[2] * ref[0] - dd[0] * ref[2],
                      dd[0] * ref[1] - dd[1] * ref[0]])
            v = [dd[1] * u[2] - dd[2] * u[1], dd[2] * u[0] - dd[0] * u[2],
                 dd[0] * u[1] - dd[1] * u[0]]
            child = norm([dd[k] * math.cos(tilt) +
                          (u[k] * math.cos(turn) + v[k] * math.sin(turn)) * math.sin(tilt)
                          for k in range(3)])
            queue.append((cur, pos, child, length * rng.uniform(0.62, 0.78), r * 0.7))
    with open(path, "w") as out:
        for i, (x, y, z, r, parent) in enumerate(nodes, 1):
            out.write(f"{i} 3 {x:.4f} {y:.4f} {z:.4f} {r:.4f} {parent}\n")
    return len(nodes)


def write_torus(path, faces):
    u_count = int(math.sqrt(faces / 2 * 3))
    v_count = max(3, faces // (2 * u_count))
    big, small, cy = 35.0, 12.0, 70.0
    with open(path, "w") as out:
        out.write(f"OFF\n{u_count * v_count} {2 * u_count * v_count} 0\n")
        for i in range(u_count):
            a = 2 * math.pi * i / u_count
            for j in range(v_count):
                b = 2 * math.pi * j / v_count
                w = big + small * math.cos(b)
                out.write(f"{w * math.cos(a):.4f} {cy + small * math.sin(b):.4f} "
                          f"{w * math.sin(a):.4f}\n")
        for i in range(u_count):
            for j in range(v_count):
                p = i * v_count + j
                q = ((i + 1) % u_count) * v_count + j
                p1 = i * v_count + (j + 1) % v_count
                q1 = ((i + 1) % u_count) * v_count + (j + 1) % v_count
                out.write(f"3 {p} {q} {q1}\n3 {p} {q1} {p1}\n")
    return 2 * u_count * v_count


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out_dir = sys.argv[1]
    nodes = int(sys.argv[2]) if len(sys.argv) > 2 else 100_000
    faces = int(sys.argv[3]) if len(sys.argv) > 3 else 1_000_000
    os.makedirs(out_dir, exist_ok=True)
    n = write_tree(os.path.join(out_dir, "tree.swc"), nodes)
    f = write_torus(os.path.join(out_dir, "torus.off"), faces)
    print(f"tree.swc: {n} nodes; torus.off: {f} faces")


if __name__ == "__main__":
    main()
