#!/usr/bin/env python3
"""The PLATINUm corpus: extract its domain/problem pairs from the project's git history, and
survey keen on them.

PLATINUm (github:pstlab/PLATINUm) deleted its examples from HEAD; every `.pdl` that ever existed
in any branch is taken at the newest commit that still holds it, and paired with the `.ddl` of
that same commit which declares the domain the problem names (`PROBLEM p (DOMAIN d)`) and
every component the problem uses, the one nearest to it in the tree (then the one whose file
name shares the longest prefix with the problem's). The corpus is never part of keen's repository: `extract` writes it
to a directory of your choice.

    scripts/platinum-corpus.py extract --git /path/to/PLATINUm/.git --out /tmp/platinum
    scripts/platinum-corpus.py goac --git /path/to/PLATINUm/.git --out /tmp/goac
    scripts/platinum-corpus.py goac-table --corpus /tmp/goac --keen target/release/keen \
        --out /tmp/goac.md [-- extra keen plan flags]
    scripts/platinum-corpus.py survey --corpus /tmp/platinum --keen target/release/keen \
        --out /tmp/survey.csv [--jobs 2] [--only goac] [-- extra keen plan flags]

`goac` writes the paper authors' 72 GOAC pairs as the paper pairs them: domain
`GOAC-Domain-PM3-controll{N}_{F}flex.ddl` (N pictures, F flexibility) with problem
`GOAC-Problem-Comm-Stand_alone{N}_{K}wind.pdl` (K communication windows), from the last commit
that holds them.

`goac-table` runs the whole pipeline (`--semantics instantaneous`, the paper's setting) on each
GOAC pair twice, plain and `--optimal`, and writes the table of execution durations (mean ± sd
of the simulated runs) beside the paper's Fig. 8, and the model sizes beside its Fig. 4.

`survey` runs `keen plan --only verify --allow-non-dc` on every pair without resources
(`--resources only`: with them; `all`: both) and sorts each answer into an outcome: `plan` (a consistent plan the validator
accepts), `no-plan` (the search proved none), `limit`, `input-error`, `bug`, `crash`, `timeout`.
It prints the counts and, per outcome, the most common first lines of keen's answer.
"""

import argparse
import collections
import csv
import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

DOMAIN_DECL = re.compile(rb"\bDOMAIN\s+([A-Za-z_][A-Za-z0-9_\-]*)\s*\{")
PROBLEM_DOMAIN = re.compile(rb"\(\s*DOMAIN\s+([A-Za-z_][A-Za-z0-9_\-]*)\s*\)")
COMPONENT_DECL = re.compile(rb"\bCOMPONENT\s+([A-Za-z_][A-Za-z0-9_\-]*)")
COMPONENT_USE = re.compile(rb"\b([A-Za-z_][A-Za-z0-9_\-]*)\s*\.\s*[A-Za-z_][A-Za-z0-9_\-]*\s*\.")
RESOURCE = re.compile(rb"\b(RenewableResource|ConsumableResource|Reservoir)\b")


def git(repo, *args):
    return subprocess.run(["git", "--git-dir", repo, *args], check=True,
                          capture_output=True).stdout


def extract(args):
    repo = args.git
    # Commits newest first by commit date, so the first tree that holds a path is its newest.
    commits = git(repo, "rev-list", "--all", "--date-order").decode().split()
    newest = {}  # pdl path -> commit
    trees = {}   # commit -> {path: blob}
    for c in commits:
        entries = {}
        for line in git(repo, "ls-tree", "-r", c).decode("utf-8", "replace").splitlines():
            meta, path = line.split("\t", 1)
            if path.endswith((".pdl", ".ddl")):
                entries[path] = meta.split()[2]
        trees[c] = entries
        for path in entries:
            if path.endswith(".pdl") and path not in newest:
                newest[path] = c
    os.makedirs(args.out, exist_ok=True)
    blobs = {}

    def blob(b):
        if b not in blobs:
            blobs[b] = git(repo, "cat-file", "blob", b)
        return blobs[b]

    rows = []
    for n, pdl in enumerate(sorted(newest)):
        c = newest[pdl]
        text = blob(trees[c][pdl])
        m = PROBLEM_DOMAIN.search(text)
        want = m.group(1) if m else None
        uses = set(COMPONENT_USE.findall(text))
        candidates = []
        for path, b in trees[c].items():
            if path.endswith(".ddl"):
                d = DOMAIN_DECL.search(blob(b))
                if d and d.group(1) == want:
                    common = os.path.commonpath([pdl, path]) if "/" in pdl else ""
                    # Several files may declare the same domain name (versions, variants):
                    # the one that declares every component the problem names, then the
                    # nearest in the tree.
                    missing = len(uses - set(COMPONENT_DECL.findall(blob(b))))
                    stem = len(os.path.commonprefix([os.path.basename(pdl),
                                                     os.path.basename(path)]))
                    candidates.append((missing, -len(common), -stem, path))
        pair_dir = os.path.join(args.out, f"{n:04d}")
        os.makedirs(pair_dir, exist_ok=True)
        with open(os.path.join(pair_dir, os.path.basename(pdl)), "wb") as f:
            f.write(text)
        ddl = ""
        resources = False
        if candidates:
            ddl = sorted(candidates)[0][-1]
            dtext = blob(trees[c][ddl])
            resources = bool(RESOURCE.search(dtext))
            with open(os.path.join(pair_dir, os.path.basename(ddl)), "wb") as f:
                f.write(dtext)
        rows.append({"pair": f"{n:04d}", "commit": c[:8], "problem": pdl, "domain": ddl,
                     "resources": int(resources)})
    with open(os.path.join(args.out, "pairs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    unpaired = sum(1 for r in rows if not r["domain"])
    print(f"{len(rows)} problems, {unpaired} without a domain, "
          f"{sum(r['resources'] for r in rows)} with resources -> {args.out}")


GOAC_DIR = "benchmarking/goac"


def goac(args):
    repo = args.git
    commit = git(repo, "rev-list", "--all", "-1", "--",
                 f"{GOAC_DIR}/dom/GOAC-Domain-PM3-controll1_0flex.ddl").decode().strip()
    # That commit may be the one deleting them: take the newest tree that still has them.
    for c in git(repo, "rev-list", commit).decode().split():
        names = git(repo, "ls-tree", "-r", "--name-only", c).decode().splitlines()
        if f"{GOAC_DIR}/dom/GOAC-Domain-PM3-controll1_0flex.ddl" in names:
            break
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for n in range(1, 7):
        for flex in (0, 10, 20):
            for k in range(1, 5):
                ddl = f"{GOAC_DIR}/dom/GOAC-Domain-PM3-controll{n}_{flex}flex.ddl"
                pdl = f"{GOAC_DIR}/prob/GOAC-Problem-Comm-Stand_alone{n}_{k}wind.pdl"
                pair = f"p{n}-w{k}-f{flex}"
                os.makedirs(os.path.join(args.out, pair), exist_ok=True)
                for path in (ddl, pdl):
                    with open(os.path.join(args.out, pair, os.path.basename(path)), "wb") as f:
                        f.write(git(repo, "show", f"{c}:{path}"))
                rows.append({"pair": pair, "commit": c[:8], "problem": pdl, "domain": ddl,
                             "resources": 0})
    with open(os.path.join(args.out, "pairs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"{len(rows)} GOAC pairs from {c[:8]} -> {args.out}")


# The paper's Fig. 8: mean execution duration (± sd) of 20 runs, by pictures (1-5), windows
# (1-4), flexibility (0, 10, 20); None is the paper's N/A. Plain controllers, then optimal.
PAPER_FIG8 = {
    "plain": {
        1: [(139, 146, 148), (131, 142, 141), (132, 137, 145), (116, 139, 138)],
        2: [(243, 211, 243), (198, 232, 238), (213, 231, 230), (157, 177, 184)],
        3: [(242, 291, 339), (238, 313, 336), (231, 284, 337), (230, 211, 224)],
        4: [(431, 427, 542), (421, 415, 437), (423, 401, 423), (409, 403, None)],
        5: [(535, 537, 542), (507, 527, 536), (538, 525, 528), (529, None, None)],
    },
    "optimal": {
        1: [(98, 118, 132), (81, 97, 121), (78, 87, 108), (66, 94, 99)],
        2: [(173, 194, 229), (167, 211, 218), (145, 176, 201), (142, 153, 167)],
        3: [(237, 286, 332), (231, 307, 327), (227, 279, 331), (223, 209, 218)],
        4: [(428, 428, 432), (418, 411, 430), (420, 397, 421), (404, 401, None)],
        5: [(512, 527, 531), (494, 518, 521), (528, 511, 507), (511, None, None)],
    },
}
# The paper's Fig. 4: model bytes and locations by pictures (1-5) and windows (1-4).
PAPER_FIG4 = {
    1: [(8108, 29), (8108, 29), (8671, 33), (8960, 35)],
    2: [(10094, 39), (10370, 39), (10674, 43), (10936, 45)],
    3: [(13051, 53), (13326, 53), (13603, 57), (13892, 59)],
    4: [(14102, 59), (14378, 63), (14655, 65), (14943, 69)],
    5: [(18151, 69), (16402, 70), (16678, 73), (16967, 75)],
}


def goac_table(args):
    import json
    with open(os.path.join(args.corpus, "pairs.csv")) as f:
        rows = list(csv.DictReader(f))

    def run(r, optimal):
        cmd = plan_command(args, r, "--format", "json")
        if optimal:
            cmd.append("--optimal")
        try:
            p = subprocess.run(cmd, capture_output=True, timeout=args.timeout * 4 + 60)
        except subprocess.TimeoutExpired:
            return {"exit_code": None}
        try:
            return json.loads(p.stdout)
        except ValueError:
            return {"exit_code": p.returncode, "raw": (p.stdout + p.stderr).decode()[:300]}

    def cell(rep):
        sim = (rep.get("simulation") or {}).get("random")
        if sim and sim.get("violations") == 0:
            return f"{sim['mean']:.0f}±{sim['sd']:.0f}"
        nat = rep.get("native_dc") or {}
        if nat.get("dynamically_controllable") is False:
            return "not DC"
        errs = rep.get("errors") or []
        if rep.get("exit_code") is None:
            return "timeout"
        why = (errs[0] if errs else rep.get("raw", ""))
        why = why if isinstance(why, str) else json.dumps(why)
        return f"exit {rep.get('exit_code')}: {why[:60]}"

    results = {}
    jobs = [(r, opt) for r in rows for opt in (False, True)]
    with ThreadPoolExecutor(args.jobs) as pool:
        for (r, opt), rep in zip(jobs, pool.map(lambda j: run(*j), jobs)):
            results[(r["pair"], opt)] = rep
    out = ["# GOAC: the paper authors' 72 pairs through keen", "",
           f"keen flags: `{' '.join(args.extra)}`; each cell: keen (paper). Execution duration: "
           "mean ± sd of the 20 random-nature runs of the controller.", ""]
    for opt, name in ((False, "plain"), (True, "optimal")):
        out += [f"## Execution duration, {name} controllers (Fig. 8{'b' if opt else 'a'})", "",
                "| pictures | windows | flex 0 | flex 10 | flex 20 |", "|---|---|---|---|---|"]
        for n in range(1, 7):
            for k in range(1, 5):
                cells = []
                for i, flex in enumerate((0, 10, 20)):
                    ours = cell(results.get((f"p{n}-w{k}-f{flex}", opt), {}))
                    paper = PAPER_FIG8[name].get(n, [None] * 4)[k - 1]
                    theirs = "–" if paper is None or paper[i] is None else paper[i]
                    cells.append(f"{ours} ({theirs})")
                out.append(f"| {n} | {k} | " + " | ".join(cells) + " |")
        out.append("")
    out += ["## Model size (Fig. 4; flex 0, plain)", "",
            "| pictures | windows | bytes | locations | game states | verdicts native/game |",
            "|---|---|---|---|---|---|"]
    for n in range(1, 7):
        for k in range(1, 5):
            rep = results.get((f"p{n}-w{k}-f0", False), {})
            g = rep.get("game_dc") or {}
            m = g.get("model") or {}
            paper = PAPER_FIG4.get(n, [None] * 4)[k - 1]
            pb, pl = paper if paper else ("–", "–")
            nat = (rep.get("native_dc") or {}).get("dynamically_controllable")
            out.append(f"| {n} | {k} | {m.get('bytes', '–')} ({pb}) | {m.get('locations', '–')} "
                       f"({pl}) | {g.get('states', '–')} | {nat}/{g.get('verdict', '–')} |")
    with open(args.out, "w") as f:
        f.write("\n".join(out) + "\n")
    codes = collections.Counter(str(rep.get("exit_code")) for rep in results.values())
    print(f"{len(rows)} pairs, {len(results)} runs; exit codes {dict(codes)} -> {args.out}")


def plan_command(args, r, *flags):
    """`keen plan` on pair `r` of the corpus, with `flags`, the planning limit and the user's
    extra flags."""
    d = os.path.join(args.corpus, r["pair"])
    return [args.keen, "plan", "--domain", os.path.join(d, os.path.basename(r["domain"])),
            "--problem", os.path.join(d, os.path.basename(r["problem"])), *flags,
            "--timeout", str(args.timeout), *args.extra]


def outcome(rc, out):
    low = out.lower()
    if rc is None:
        return "timeout"
    if "bug" in out.split(":")[0].lower() or "\nbug" in low or low.startswith("bug") or "BUG" in out:
        return "bug"
    if rc not in (0, 1, 2, 3) or "panicked" in low:
        return "crash"
    if rc == 2:
        return "input-error"
    if rc == 3:
        return "limit"
    if re.search(r"verify\s*[:|]?\s*(ok|passed|valid)", low) or rc == 0:
        return "plan"
    if "not dynamically controllable" in low or "not dc" in low:
        return "plan"
    return "no-plan"


def survey(args):
    with open(os.path.join(args.corpus, "pairs.csv")) as f:
        rows = [r for r in csv.DictReader(f) if r["domain"]]
    wanted = {"without": ["0"], "only": ["1"], "all": ["0", "1"]}[args.resources]
    rows = [r for r in rows if r["resources"] in wanted]
    if args.only:
        rows = [r for r in rows if args.only in r["problem"]]

    def run(r):
        cmd = plan_command(args, r, "--only", "verify", "--allow-non-dc")
        try:
            p = subprocess.run(cmd, capture_output=True, timeout=args.timeout * 3 + 10)
            out = (p.stdout + p.stderr).decode("utf-8", "replace")
            return r, p.returncode, out
        except subprocess.TimeoutExpired:
            return r, None, ""

    results = []
    with ThreadPoolExecutor(args.jobs) as pool:
        for r, rc, out in pool.map(run, rows):
            kind = outcome(rc, out)
            first = next((l.strip() for l in out.splitlines()
                          if re.search(r"error|no plan|bug|panick|limit|infeasible|exhausted", l,
                                       re.I)), "")
            results.append({**r, "rc": "" if rc is None else rc, "outcome": kind,
                            "why": first[:200]})
    with open(args.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(results[0]))
        w.writeheader()
        w.writerows(results)
    counts = collections.Counter(r["outcome"] for r in results)
    total = len(results)
    print(f"{total} pairs ({args.resources} resources)")
    for k, v in counts.most_common():
        print(f"  {k:12} {v:5}  {100 * v / total:5.1f} %")
    for k in counts:
        if k == "plan":
            continue
        whys = collections.Counter(re.sub(r"\d+", "N", r["why"]) for r in results
                                   if r["outcome"] == k)
        print(f"\n{k}:")
        for why, v in whys.most_common(args.top):
            print(f"  {v:5}  {why}")


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    e = sub.add_parser("extract")
    e.add_argument("--git", required=True)
    e.add_argument("--out", required=True)
    g = sub.add_parser("goac")
    g.add_argument("--git", required=True)
    g.add_argument("--out", required=True)

    def runner(name, timeout):
        r = sub.add_parser(name)
        r.add_argument("--corpus", required=True)
        r.add_argument("--keen", default="target/release/keen")
        r.add_argument("--out", required=True)
        r.add_argument("--jobs", type=int, default=2)
        r.add_argument("--timeout", type=int, default=timeout, help="keen's planning limit (s)")
        r.add_argument("extra", nargs="*")
        return r

    runner("goac-table", 60)
    s = runner("survey", 10)
    s.add_argument("--only", default="")
    s.add_argument("--top", type=int, default=8)
    s.add_argument("--resources", choices=["without", "only", "all"], default="without",
                   help="which pairs by their domain's resources")
    args = ap.parse_args()
    {"extract": extract, "goac": goac, "goac-table": goac_table, "survey": survey}[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())
