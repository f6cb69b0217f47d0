#!/usr/bin/python3
"""Writes the SWC file of the README's import figure: N nodes (default
1 000 000, 44 MB), a chain with a branch every 50 nodes to a random earlier
node, random positions and radii, always the same file (seed 1).

    /usr/bin/python3 tests/bench/make_swc.py big.swc
    /usr/bin/time -f %e build/client/cli/skeletonlab import big.swc
"""
import random
import sys


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "big.swc"
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 1000000
    random.seed(1)
    with open(path, "w") as f:
        f.write("# generated\n")
        for i in range(1, n + 1):
            parent = -1 if i == 1 else (i - 1 if i % 50 else random.randint(1, i - 1))
            f.write(f"{i} 3 {i * 0.01:.3f} {random.uniform(0, 100):.3f} "
                    f"{random.uniform(0, 100):.3f} {random.uniform(0.1, 2):.3f} {parent}\n")


if __name__ == "__main__":
    main()
