#!/usr/bin/env python3
"""Reference implementation that produced the expected results of the golden
cases for `resample` and `approximate` (tests/data/golden/<algo>/<case>/).

Written separately from the C++ code, from the operations' definitions, with
plain Python floats:

* resample: the chain is cut at its ends and articulations; the new interior
  nodes are shared out one by one to the stretch with the largest spacing
  (length / (nodes + 1), ties to the first stretch); each stretch is sampled
  uniformly by arc length along the polyline, or along the centripetal
  Catmull-Rom curve through the chain's nodes (arc length tabulated with 16
  chords per segment, ends reflected, the neighbours beyond a stretch's ends as
  outer control points), radii interpolated linearly.
* approximate: per stretch, recursive Douglas-Peucker with the distance to the
  chord segment, or the radius-distance walk.

Usage: reference.py CASE_DIR   (reads input.txt and options.txt, prints
expected.txt).
"""
import math
import os
import sys


def read_case(case_dir):
    nodes = []
    with open(f"{case_dir}/input.txt") as f:
        for line in f:
            line = line.split("#")[0].split()
            if not line:
                continue
            x, y, z, r = map(float, line[:4])
            nodes.append(((x, y, z), r, len(line) > 4 and line[4] == "a"))
    options = {}
    with open(f"{case_dir}/options.txt") as f:
        for line in f:
            line = line.split("#")[0].split()
            if line:
                options[line[0]] = line[1]
    return nodes, options


def sub(a, b):
    return tuple(p - q for p, q in zip(a, b))


def add(a, b):
    return tuple(p + q for p, q in zip(a, b))


def mul(s, a):
    return tuple(s * p for p in a)


def norm(a):
    return math.sqrt(sum(p * p for p in a))


def lerp(a, b, t):
    return tuple(p + t * (q - p) for p, q in zip(a, b))


def stretches(nodes):
    fixed = [0] + [i for i in range(1, len(nodes) - 1) if nodes[i][2]] + [len(nodes) - 1]
    return list(zip(fixed[:-1], fixed[1:]))


def length(points):
    return sum(norm(sub(points[i + 1], points[i])) for i in range(len(points) - 1))


def share(lengths, total):
    counts = [0] * len(lengths)
    for _ in range(total):
        best = max(range(len(lengths)), key=lambda k: (lengths[k] / (counts[k] + 1), -k))
        counts[best] += 1
    return counts


def sample_polyline(points, radii, count):
    cum = [0.0]
    for i in range(len(points) - 1):
        cum.append(cum[-1] + norm(sub(points[i + 1], points[i])))
    out = []
    for j in range(1, count - 1):
        target = cum[-1] * j / (count - 1)
        seg = 0
        while seg + 2 < len(points) and cum[seg + 1] < target:
            seg += 1
        t = (target - cum[seg]) / (cum[seg + 1] - cum[seg])
        t = min(1.0, max(0.0, t))
        out.append((lerp(points[seg], points[seg + 1], t),
                    radii[seg] + t * (radii[seg + 1] - radii[seg])))
    return out


def catmull_rom(p0, p1, p2, p3, u):
    if u <= 0:
        return p1
    if u >= 1:
        return p2
    d12 = math.sqrt(norm(sub(p2, p1)))
    if d12 == 0:
        return p1
    d01 = math.sqrt(norm(sub(p1, p0)))
    if d01 == 0:
        p0, d01 = sub(mul(2, p1), p2), d12
    d23 = math.sqrt(norm(sub(p3, p2)))
    if d23 == 0:
        p3, d23 = sub(mul(2, p2), p1), d12
    t0, t1 = 0.0, d01
    t2 = t1 + d12
    t3 = t2 + d23
    t = t1 + u * d12

    def mix(a, b, ta, tb):
        return add(mul((tb - t) / (tb - ta), a), mul((t - ta) / (tb - ta), b))

    a1 = mix(p0, p1, t0, t1)
    a2 = mix(p1, p2, t1, t2)
    a3 = mix(p2, p3, t2, t3)
    b1 = mix(a1, a2, t0, t2)
    b2 = mix(a2, a3, t1, t3)
    return mix(b1, b2, t1, t2)


def sample_catmull_rom(points, radii, count, before, after, sub_count=16):
    n = len(points)

    def control(i):
        if i < 0:
            return before if before is not None else sub(mul(2, points[0]), points[1])
        if i >= n:
            return after if after is not None else sub(mul(2, points[-1]), points[-2])
        return points[i]

    def curve(seg, u):
        return catmull_rom(control(seg - 1), control(seg), control(seg + 1), control(seg + 2), u)

    table = [0.0]
    prev = points[0]
    for seg in range(n - 1):
        for k in range(1, sub_count + 1):
            q = curve(seg, k / sub_count)
            table.append(table[-1] + norm(sub(q, prev)))
            prev = q
    out = []
    pos = 0
    for j in range(1, count - 1):
        target = table[-1] * j / (count - 1)
        while pos + 2 < len(table) and table[pos + 1] < target:
            pos += 1
        step = table[pos + 1] - table[pos]
        frac = min(1.0, max(0.0, (target - table[pos]) / step)) if step > 0 else 0.0
        seg = pos // sub_count
        u = (pos % sub_count + frac) / sub_count
        out.append((curve(seg, u), radii[seg] + u * (radii[seg + 1] - radii[seg])))
    return out


def resample(nodes, options):
    points = [n[0] for n in nodes]
    radii = [n[1] for n in nodes]
    parts = stretches(nodes)
    lengths = [length(points[b:e + 1]) for b, e in parts]
    fixed = len(parts) + 1
    mode = options.get("mode", "count")
    if mode == "count":
        counts = share(lengths, int(options["count"]) - fixed)
    elif mode == "percentage":
        total = max(fixed, int(math.floor(float(options["percentage"]) / 100 * len(nodes) + 0.5)))
        counts = share(lengths, total - fixed)
    else:
        spacing = float(options["spacing"])
        counts = [max(0, int(math.floor(l / spacing + 0.5)) - 1) for l in lengths]
    smooth = options.get("curve", "polyline") == "catmull_rom"
    out = [(points[0], radii[0])]
    for (b, e), m in zip(parts, counts):
        if smooth:
            before = points[b - 1] if b > 0 else None
            after = points[e + 1] if e + 1 < len(points) else None
            out += sample_catmull_rom(points[b:e + 1], radii[b:e + 1], m + 2, before, after)
        else:
            out += sample_polyline(points[b:e + 1], radii[b:e + 1], m + 2)
        out.append((points[e], radii[e]))
    return out


def segment_distance(p, a, b):
    ab = sub(b, a)
    len2 = sum(c * c for c in ab)
    if len2 == 0:
        return norm(sub(p, a))
    t = min(1.0, max(0.0, sum(x * y for x, y in zip(sub(p, a), ab)) / len2))
    return norm(sub(p, add(a, mul(t, ab))))


def douglas_peucker(points, lo, hi, tol, keep):
    best, best_d = None, -1.0
    for i in range(lo + 1, hi):
        d = segment_distance(points[i], points[lo], points[hi])
        if d > best_d:
            best, best_d = i, d
    if best is not None and best_d > tol:
        keep.add(best)
        douglas_peucker(points, lo, best, tol, keep)
        douglas_peucker(points, best, hi, tol, keep)


def approximate(nodes, options):
    points = [n[0] for n in nodes]
    radii = [n[1] for n in nodes]
    keep = {0, len(nodes) - 1}
    for b, e in stretches(nodes):
        keep.add(b)
        keep.add(e)
        if options["method"] == "douglas_peucker":
            douglas_peucker(points, b, e, float(options["tolerance"]), keep)
        else:
            scale = float(options["scale"])
            last = b
            for i in range(b + 1, e):
                if norm(sub(points[i], points[last])) >= scale * (radii[i] + radii[last]):
                    keep.add(i)
                    last = i
    return [(points[i], radii[i]) for i in sorted(keep)]


def main():
    case_dir = sys.argv[1]
    nodes, options = read_case(case_dir)
    algo = os.path.basename(os.path.dirname(os.path.abspath(case_dir)))
    result = resample(nodes, options) if algo == "resample" else approximate(nodes, options)
    print("# x y z radius, from node 0 along the chain")
    for (x, y, z), r in result:
        print(f"{x:.17g} {y:.17g} {z:.17g} {r:.17g}")


if __name__ == "__main__":
    main()
