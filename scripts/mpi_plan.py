#!/usr/bin/python3
"""The slice plan of build/bin/mpi/railmodal-eigs for other rank counts, replayed from a run's log.

Reads the log (stderr of `mpirun -np R build/bin/mpi/railmodal-eigs ...`): each slice's class, index, modes and
seconds ("mpi: rank r, odd slice k of K [a, b] Hz: m modes, s solves, t s"), the classes' mode counts, and the
times of the limit's counts, the boundaries, the solve phase and the merge. For each rank count N it assigns
the ranks to the classes as the tool does (docs/formulation.md eq. 2.6m: ranks 0..C-1 class r, each further
rank the class with the most modes per rank), hands out the same slices with the same measured times (each
rank its class's next slice from the top down, then the other class's), and prints which rank solves which slice and the
predicted critical path: limit counts + boundaries (one factorisation per boundary and round, over the class's
ranks) + the last rank's end + the merge; then to the artifact: the check and the projections and the write
(rank 0). On one node (N up to --ranks-per-node) rank 0 checks and projects on the node's cores, as measured;
on more nodes the ranks do by blocks of rows (eq. 2.7g): their measured flops scaled by the node's share of the
ranks, plus rank 0 sending the rows (the time measured when the run spread them, else 0: say so). For the run's own rank count the measured solve phase is printed
next to the prediction (the check of the model). The same slices: more ranks than slices only shorten the path
to the largest slice; choose --slice-modes ~ modes per class / ranks per class for N beyond that.

Usage: /usr/bin/python3 scripts/mpi_plan.py run.log [--ranks 4 16 64]
"""
import argparse
import heapq
import math
import re

SLICE = re.compile(r"mpi: rank (\d+), (\w+) slice (\d+) of (\d+) \[([-\d.e+]+), ([-\d.e+]+)\] Hz: (\d+) modes, "
                   r"(\d+) solves, ([\d.e+-]+) s")
CLASS = re.compile(r"mpi: (\w+) class, (\d+) modes in (\d+) slices")
LIMIT = re.compile(r"mpi: \d+ modes below [\d.e+]+ Hz on (\d+) ranks \(counted in ([\d.e+-]+) s\)")
PLACED = re.compile(r"mpi: slice boundaries placed in ([\d.e+-]+) s")
DONE = re.compile(r"mpi: rank (\d+) solved \d+ slices in [\d.e+-]+ s, done at ([\d.e+-]+) s")
MERGED = re.compile(r"mpi: modes gathered and merged in ([\d.e+-]+) s")
SENT = re.compile(r"mpi: the modes' rows sent to the ranks in ([\d.e+-]+) s")
CHECKED = re.compile(r"checked the residuals and M-orthonormality in ([\d.e+-]+) s")
PROJECTED = re.compile(r"projected [\w, ]+ in ([\d.e+-]+) s")
WROTE = re.compile(r"wrote the artifact in ([\d.e+-]+) s")


def read_log(path):
    run = {"slices": {}, "classes": {}, "limit": 0.0, "placed": 0.0, "done": {}, "merged": 0.0, "ranks": 1,
           "sent": 0.0, "checked": 0.0, "projected": 0.0, "wrote": 0.0}
    with open(path, errors="replace") as log:
        for line in log:
            if m := SLICE.search(line):
                name, index = m.group(2), int(m.group(3)) - 1
                run["slices"][(name, index)] = {"rank": int(m.group(1)), "modes": int(m.group(7)),
                                                "seconds": float(m.group(9)), "band": (m.group(5), m.group(6))}
            elif m := CLASS.search(line):
                run["classes"][m.group(1)] = (int(m.group(2)), int(m.group(3)))
            elif m := LIMIT.search(line):
                run["ranks"] = int(m.group(1))
                run["limit"] = max(run["limit"], float(m.group(2)))
            elif m := PLACED.search(line):
                run["placed"] = max(run["placed"], float(m.group(1)))
            elif m := DONE.search(line):
                run["done"][int(m.group(1))] = float(m.group(2))
            elif m := MERGED.search(line):
                run["merged"] = float(m.group(1))
            else:
                for key, pattern in (("sent", SENT), ("checked", CHECKED), ("projected", PROJECTED),
                                     ("wrote", WROTE)):
                    if m := pattern.search(line):
                        run[key] = float(m.group(1))
    if not run["slices"]:
        raise SystemExit(f"{path}: no 'mpi: rank r, <class> slice' lines (a log of bin/mpi/railmodal-eigs?)")
    return run


def plan_ranks(modes, size):
    """Eq. 2.6m: the class each rank prefers."""
    plan, ranks = [], [0] * len(modes)
    for r in range(size):
        c = r % len(modes)
        if r >= len(modes):
            for other in range(len(modes)):
                if modes[other] * ranks[c] > modes[c] * ranks[other]:
                    c = other
        plan.append(c)
        ranks[c] += 1
    return plan


def simulate(names, times, plan):
    """List scheduling as the tool's counters hand the slices out: (end of each rank, slices of each rank)."""
    next_slice = [0] * len(names)
    free = [(0.0, r) for r in range(len(plan))]
    heapq.heapify(free)
    order = {r: [(plan[r] + step) % len(names) for step in range(len(names))] for r in range(len(plan))}
    assigned = {r: [] for r in range(len(plan))}
    end = [0.0] * len(plan)
    while free:
        now, r = heapq.heappop(free)
        for c in order[r]:
            if next_slice[c] < len(times[c]):
                k = len(times[c]) - 1 - next_slice[c]  # from the top down, as the tool
                next_slice[c] += 1
                assigned[r].append(f"{names[c]} {k + 1}")
                end[r] = now + times[c][k]
                heapq.heappush(free, (end[r], r))
                break
    return end, assigned


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("log")
    parser.add_argument("--ranks", type=int, nargs="+", default=[4, 16, 64])
    parser.add_argument("--ranks-per-node", type=int, default=2, help="ranks on one node (this machine: 2)")
    args = parser.parse_args()
    run = read_log(args.log)
    names = [name for name in ("even", "odd", "whole") if name in run["classes"]]
    times = [[run["slices"][(name, k)]["seconds"] for k in range(run["classes"][name][1])] for name in names]
    modes = [run["classes"][name][0] for name in names]
    measured_ranks = run["ranks"]
    print(f"{args.log}: {measured_ranks} ranks; " + ", ".join(
        f"{name} {modes[c]} modes in {len(times[c])} slices ({sum(times[c]):.1f} s, largest {max(times[c]):.1f} s)"
        for c, name in enumerate(names)))
    print(f"limit counts {run['limit']:.1f} s, boundaries {run['placed']:.1f} s, merge {run['merged']:.1f} s; "
          f"rows sent {run['sent']:.1f} s, check {run['checked']:.1f} s (with the sending), projections "
          f"{run['projected']:.1f} s, write {run['wrote']:.1f} s")
    measured_plan = plan_ranks(modes, measured_ranks)
    measured_ranks_of = [max(1, measured_plan.count(c)) for c in range(len(names))]
    for size in sorted(set([measured_ranks] + args.ranks)):
        plan = plan_ranks(modes, size)
        end, assigned = simulate(names, times, plan)
        # Boundaries: one factorisation per boundary and round, spread over the class's ranks.
        boundaries = max(math.ceil(len(times[c]) / max(1, plan.count(c))) /
                         math.ceil(len(times[c]) / measured_ranks_of[c]) for c in range(len(names)))
        path = run["limit"] + boundaries * run["placed"] + max(end) + run["merged"]
        # The check and projections: on rank 0's node as measured, or by blocks of rows over the nodes (their
        # flops split, not the sending).
        flops = run["checked"] - run["sent"] + run["projected"]
        node = min(measured_ranks, args.ranks_per_node) if run["sent"] > 0 else args.ranks_per_node
        spread = size > args.ranks_per_node
        checks = run["sent"] + flops * node / size if spread else flops
        artifact = path + checks + run["wrote"]
        print(f"\n{size} ranks: solve phase {max(end):.1f} s (ranks busy {min(end):.1f}-{max(end):.1f} s), "
              f"critical path {path:.1f} s to the merged modes, {artifact:.1f} s to the artifact")
        if spread and run["sent"] == 0:
            print("  (spread over the nodes: the run did not send the rows, their time is left out)")
        if size == measured_ranks and run["done"]:
            print(f"  measured solve phase {max(run['done'].values()):.1f} s")
        if size <= 16:
            for r in range(size):
                print(f"  rank {r} ({names[plan[r]]}): {', '.join(assigned[r]) or '-'} -> {end[r]:.1f} s")


if __name__ == "__main__":
    main()
