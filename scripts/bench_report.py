#!/usr/bin/env python3
"""Composes the benchmark report from bench_pipeline's JSON, times the
`reebtool skeleton` command end to end against CGAL's mean curvature flow
skeleton (cgal_peer) on the comparison meshes, fits growth exponents, and
writes results.md and results.json."""
import argparse, json, math, os, platform, statistics, subprocess, sys, time

ap = argparse.ArgumentParser()
ap.add_argument("--build", default="build")
ap.add_argument("--out", default="benchmarks/results")
ap.add_argument("--peer-timeout", type=float, default=1800.0)
args = ap.parse_args()

gen = json.load(open(os.path.join(args.out, "pipeline_generated.json")))
real = json.load(open(os.path.join(args.out, "pipeline_real.json")))
tool = os.path.join(args.build, "apps", "reebtool", "reebtool")
peer = os.path.join(args.build, "benchmarks", "cgal_peer")
stages = ["load", "cap", "curvature", "morse", "reeb", "skeleton", "inside", "end_to_end"]

def fit(rows, stage, key="median_s"):
    if any(key not in r["stages"].get(stage, {}) for r in rows):
        return None
    pts = [(math.log(r["triangles"]), math.log(r["stages"][stage][key]))
           for r in rows if r["stages"][stage][key] > 0]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts); my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx > 0 else None

def timed(cmd, repeats, timeout):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        times.append(time.perf_counter() - t0)
        if p.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()[:200]}")
    return statistics.median(times), p.stdout

# Peer comparison: reebtool skeleton (process wall time, load included) vs CGAL.
compare = []
data = "../shared/data"
candidates = [os.path.join(data, "cgal", "hand.off"), os.path.join(data, "cgal", "homer.off"),
              os.path.join(data, "psb", "off", "1.off"), os.path.join(data, "cgal", "dino.off")]
candidates = [c for c in candidates if os.path.exists(c)]
candidates += [r["mesh"] for r in gen if r.get("family", "humanoid") == "humanoid"
               and (40000 <= r["triangles"] <= 60000 or 800000 <= r["triangles"] <= 1500000)]
have_peer = os.path.exists(peer)
for mesh in candidates:
    row = {"mesh": mesh}
    try:
        ours, _ = timed([tool, "-q", "skeleton", mesh, "-o", os.devnull], 5, 600)
        row["reebtool_s"] = ours
    except Exception as e:
        row["reebtool_error"] = str(e)
    if have_peer:
        try:
            reps = 1 if "000000" in os.path.basename(mesh) else 3
            t, out = timed([peer, "skeleton", mesh], reps, args.peer_timeout)
            row["cgal"] = json.loads(out.strip().splitlines()[-1])
            row["cgal_s"] = t
            if "reebtool_s" in row:
                row["ratio"] = row["reebtool_s"] / t
                row["speedup"] = t / row["reebtool_s"]
        except subprocess.TimeoutExpired:
            row["cgal_timeout_s"] = args.peer_timeout
        except Exception as e:
            row["cgal_error"] = str(e)
    compare.append(row)
    print("compared", mesh, {k: v for k, v in row.items() if k.endswith("_s") or k == "speedup"}, file=sys.stderr)

families = sorted({r.get("family", "generated") for r in gen})
by_family = {f: [r for r in gen if r.get("family", "generated") == f] for f in families}
exps = {f: {s: fit(rows, s) for s in stages} for f, rows in by_family.items()}
cpu_exps = {f: {s: fit(rows, s, "cpu_median_s") for s in stages} for f, rows in by_family.items()}
cpu = ""
try:
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip(); break
except OSError:
    pass
machine = f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}; single-threaded stages"

def ms(r, s):
    return f"{1000 * r['stages'][s]['median_s']:.1f}" if s in r["stages"] else "n/a"

lines = ["# Benchmark results", "", f"Machine: {machine}.", f"Generated: {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} by `make bench` (scripts/bench.sh).", ""]
for f in families:
    lines += [f"## Per stage, generated {f} series (median ms)", "",
              "| triangles | runs | load | cap | curvature | morse | reeb | skeleton | inside | end to end | Mtri/s | peak MB |",
              "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in by_family[f]:
        runs = min(r['stages'][s].get('runs', 1) for s in stages if s in r['stages'])  # runs behind each median
        lines.append(f"| {r['triangles']} | {runs} | " + " | ".join(ms(r, s) for s in stages) +
                     f" | {r['triangles'] / r['stages']['end_to_end']['median_s'] / 1e6:.2f} | {r['peak_rss_mb']:.0f} |")
    lines += ["", f"Growth exponent of the {f} series (least-squares slope of log time on log triangles):", "",
              "| " + " | ".join(stages) + " |", "|" + "---:|" * len(stages),
              "| " + " | ".join(f"{exps[f][s]:.2f}" if exps[f][s] is not None else "n/a" for s in stages) + " |", "",
              f"The same fit on the medians of process CPU time (user + system) of the same runs:", "",
              "| " + " | ".join(stages) + " |", "|" + "---:|" * len(stages),
              "| " + " | ".join(f"{cpu_exps[f][s]:.2f}" if cpu_exps[f][s] is not None else "n/a" for s in stages) + " |", ""]
if real:
    lines += ["## Per stage, real meshes (median ms)", "",
              "| mesh | triangles | load | cap | curvature | morse | reeb | skeleton | inside | end to end | peak MB |",
              "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in real:
        name = os.path.relpath(r["mesh"], data) if r["mesh"].startswith(data) else r["mesh"]
        lines.append(f"| {name} | {r['triangles']} | " + " | ".join(ms(r, s) for s in stages) + f" | {r['peak_rss_mb']:.0f} |")
    lines.append("")
lines += ["## Skeleton: reebtool vs CGAL mean curvature flow skeleton", "",
          "`reebtool skeleton MESH` process wall time (load included, median of 5) against "
          "`CGAL::extract_mean_curvature_flow_skeleton` with CGAL's own reader (cgal_peer, median of 3; 1 for the largest).", "",
          "| mesh | triangles | reebtool s | CGAL s | ours / CGAL | speed-up |", "|---|---:|---:|---:|---:|---:|"]
for c in compare:
    tri = c.get("cgal", {}).get("faces", "")
    name = os.path.relpath(c["mesh"], data) if c["mesh"].startswith(data) else os.path.basename(c["mesh"])
    ours = f"{c['reebtool_s']:.3f}" if "reebtool_s" in c else "error"
    if "cgal_s" in c:
        theirs, ratio, sp = f"{c['cgal_s']:.2f}", f"{c.get('ratio', float('nan')):.4f}", f"{c.get('speedup', float('nan')):.0f}x"
    elif "cgal_timeout_s" in c:
        theirs, ratio, sp = f"> {c['cgal_timeout_s']:.0f}", "", ""
    else:
        theirs, ratio, sp = ("not built" if not have_peer else "error"), "", ""
    lines.append(f"| {name} | {tri} | {ours} | {theirs} | {ratio} | {sp} |")
lines.append("")
md = "\n".join(lines)
open(os.path.join(args.out, "results.md"), "w").write(md)
json.dump({"machine": machine, "generated": gen, "real": real, "exponents": exps, "cpu_exponents": cpu_exps, "peer_skeleton": compare},
          open(os.path.join(args.out, "results.json"), "w"), indent=2)
print(md)
