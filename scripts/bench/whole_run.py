#!/usr/bin/env python3
"""CPU and wall time of whole `acs3d` processes (docs/performance.md, issue 28 target 2).

Runs the command ROUNDS times and prints the median and minimum CPU (user + system of the child,
from getrusage) and wall time in ms. Usage:
    python3 scripts/bench/whole_run.py [ROUNDS] [-- ACS3D ARGS...]
default: 30 rounds of `target/release/acs3d run --scenario paper-seabed --variant improved`.
"""
import resource
import statistics
import subprocess
import sys
import time


def main() -> None:
    args = sys.argv[1:]
    rounds = int(args.pop(0)) if args and args[0] != "--" else 30
    if args and args[0] == "--":
        command = args[1:]
    else:
        command = ["target/release/acs3d", "run", "--scenario", "paper-seabed", "--variant", "improved"]
    cpu, wall = [], []
    for _ in range(rounds):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        wall.append((time.perf_counter() - start) * 1000)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append((after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime) * 1000)
    print(
        f"{' '.join(command)}: {rounds} rounds; CPU median {statistics.median(cpu):.1f} ms "
        f"(min {min(cpu):.1f}); wall median {statistics.median(wall):.1f} ms (min {min(wall):.1f})"
    )


if __name__ == "__main__":
    main()
