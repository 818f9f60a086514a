#!/usr/bin/env python3
"""Process times of `reebtool skeleton MESH -o OUT` (load included), for A/B runs on a shared machine.

    python3 benchmarks/process_times.py [--runs N] [--cgal CGAL_PEER] MESH... -- NAME=REEBTOOL [NAME=REEBTOOL ...]

For each mesh, every binary (and `CGAL_PEER skeleton MESH` when given, benchmarks/peers) runs once per
round, alternated, N rounds (default 21), followed by a trivial process (/bin/true) as the start-up
baseline. Prints per binary the median and minimum CPU time of the child (ru_utime + ru_stime from
os.wait4: what a loaded machine disturbs least) and of its wall time, plus the load average. Each
binary's JSON goes to $TMPDIR/process_times_NAME.json, so outputs can be compared with cmp afterwards.
A non-zero exit of any run aborts.
"""
import argparse, os, statistics, sys, tempfile, time


def run(argv):
    t0 = time.perf_counter()
    pid = os.fork()
    if pid == 0:
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, 1)
        os.dup2(fd, 2)
        try:
            os.execv(argv[0], argv)
        finally:
            os._exit(127)
    _, status, ru = os.wait4(pid, 0)
    wall = time.perf_counter() - t0
    if status != 0:
        sys.exit(f"process_times: {' '.join(argv)} failed (status {status})")
    return 1e3 * (ru.ru_utime + ru.ru_stime), 1e3 * wall


def main():
    if "--" not in sys.argv:
        sys.exit(__doc__)
    cut = sys.argv.index("--")
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=21)
    ap.add_argument("--cgal")
    ap.add_argument("meshes", nargs="+")
    args = ap.parse_args(sys.argv[1:cut])
    bins = [b.split("=", 1) for b in sys.argv[cut + 1:]]
    if not bins or any(len(b) != 2 for b in bins):
        sys.exit("process_times: give NAME=REEBTOOL after --")
    tmp = tempfile.gettempdir()
    true = "/bin/true" if os.path.exists("/bin/true") else "/usr/bin/true"
    for mesh in args.meshes:
        cmds = [(name, [path, "skeleton", mesh, "-o", os.path.join(tmp, f"process_times_{name}.json")])
                for name, path in bins]
        if args.cgal:
            cmds.append(("cgal", [args.cgal, "skeleton", mesh]))
        cmds.append(("true", [true]))
        res = {name: [] for name, _ in cmds}
        for _ in range(args.runs):
            for name, argv in cmds:
                res[name].append(run(argv))
        print(f"{mesh}: {args.runs} rounds, load average {os.getloadavg()[0]:.2f}")
        for name, r in res.items():
            cpu = [x[0] for x in r]
            wall = [x[1] for x in r]
            print(f"  {name:<10} CPU median {statistics.median(cpu):8.1f} ms (min {min(cpu):8.1f})"
                  f"   wall median {statistics.median(wall):8.1f} ms (min {min(wall):8.1f})")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
