#!/usr/bin/env python3
"""Mutated input files against every command that reads one (not ctest; see README, Robustness).

Makes N mutants of the seed files (Testing/Fuzz/corpus/vtp: VTK's encodings and our own files):
byte flips, truncations, digits and signs in the XML's numbers, edited attributes (counts, types,
header_type, format, offsets), copied and dropped spans, NaN and inf coordinates. Each mutant goes
to every command: `foam relax`, `analyze`, `render`, `simulate -i` (two steps), `generate
--from` and `check`, under a time limit. An outcome is
  refused  exit 2 with one line on stderr and nothing written
  ok       exit 0 (or 3: written, not converged), and every file written is complete
  crash    any other exit (a signal: segfault, abort)
  hang     the time limit
  dirty    a refusal that left a file or printed more than one line
Prints the counts per command and keeps every crash, hang and dirty input in OUT/findings/.

Usage: python3 scripts/fuzz-commands.py [N] [--jobs J] [--timeout S] [--out DIR] [--seed K]
       (default N = 200 mutants, i.e. 1,000 command runs)
"""
import argparse
import concurrent.futures
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COMMANDS = {
    "relax": lambda f, o: ["relax", f, "-o", o + "/out.vtp", "--max-iterations", "30",
                           "--max-seconds", "10"],
    "analyze": lambda f, o: ["analyze", f, "-o", o + "/stats"],
    "render": lambda f, o: ["render", f, "-o", o + "/pictures", "--width", "200"],
    "simulate": lambda f, o: ["simulate", "-q", "-i", f, "--steps", "2", "-o", o + "/run",
                              "--max-iterations", "30"],
    "generate": lambda f, o: ["generate", "-q", "--from", f, "-o", o + "/out.vtp"],
    "check": lambda f, o: ["check", "-q", f],
}


def mutate(data, rng):
    """One mutant of bytes `data`."""
    if not data:  # an empty file (a truncation to nothing) becomes a few random bytes
        return bytes(rng.randrange(256) for _ in range(rng.randint(1, 16)))
    kind = rng.randrange(9)
    b = bytearray(data)
    head_end = data.find(b"<AppendedData")
    head_end = len(data) if head_end < 0 else head_end
    if kind == 0:  # byte flips
        for _ in range(rng.randint(1, 8)):
            b[rng.randrange(len(b))] = rng.randrange(256)
    elif kind == 1:  # truncation
        b = b[: rng.randrange(len(b))]
    elif kind == 2:  # a number of the XML header: sign, digits, huge
        nums = [m for m in re.finditer(rb'"(-?[0-9]+)"', data[:head_end])]
        if nums:
            m = rng.choice(nums)
            new = rng.choice([b"-1", b"0", b"4611686018427387904", b"2147483648",
                              b"99999999999", m.group(1) + b"9", b"-" + m.group(1)])
            b = bytearray(data[: m.start(1)] + new + data[m.end(1):])
    elif kind == 3:  # an attribute value replaced or removed
        atts = [m for m in re.finditer(rb' (type|header_type|format|compressor|byte_order|'
                                       rb'NumberOf\w+|offset|Name|encoding)="([^"]*)"',
                                       data[:head_end])]
        if atts:
            m = rng.choice(atts)
            new = rng.choice([b"", b' %s="Float65"' % m.group(1), b' %s="UInt32"' % m.group(1),
                              b' %s="UInt64"' % m.group(1), b' %s="ascii"' % m.group(1),
                              b' %s="binary"' % m.group(1), b' %s="appended"' % m.group(1),
                              b' %s=""' % m.group(1)])
            b = bytearray(data[: m.start()] + new + data[m.end():])
    elif kind == 4:  # a span copied elsewhere
        i, j = rng.randrange(len(data)), rng.randrange(len(data))
        n = rng.randint(1, 256)
        b = bytearray(data[:j] + data[i: i + n] + data[j:])
    elif kind == 5:  # a span dropped
        i = rng.randrange(len(data))
        b = bytearray(data[:i] + data[i + rng.randint(1, 512):])
    elif kind == 6:  # NaN / inf / huge into an ascii number
        nums = [m for m in re.finditer(rb"(?<=[ >\n])-?[0-9]+\.[0-9]+(e[-+]?[0-9]+)?", data)]
        if nums:
            m = rng.choice(nums)
            new = rng.choice([b"nan", b"inf", b"-inf", b"1e308", b"1e-320"])
            b = bytearray(data[: m.start()] + new + data[m.end():])
    elif kind == 7:  # an element duplicated or removed
        els = [m for m in re.finditer(rb"<(DataArray|Piece|Points|Polys|CellData)[^>]*>",
                                      data[:head_end])]
        if els:
            m = rng.choice(els)
            if rng.random() < 0.5:
                b = bytearray(data[: m.start()] + data[m.end():])
            else:
                b = bytearray(data[: m.start()] + m.group(0) + data[m.start():])
    else:  # several of the above
        d = bytes(b)
        for _ in range(rng.randint(2, 4)):
            d = mutate(d, rng)
        b = bytearray(d)
    return bytes(b)


def run(foam, command, path, timeout):
    out = tempfile.mkdtemp(prefix="fuzzcmd-")
    try:
        p = subprocess.run([foam] + COMMANDS[command](path, out), capture_output=True,
                           timeout=timeout)
    except subprocess.TimeoutExpired:
        shutil.rmtree(out, ignore_errors=True)
        return "hang", ""
    err = p.stderr.decode(errors="replace")
    written = [os.path.join(d, f) for d, _, fs in os.walk(out) for f in fs]
    shutil.rmtree(out, ignore_errors=True)
    if p.returncode == 2 or (command == "check" and p.returncode == 1):
        lines = [l for l in err.splitlines() if l.strip()]
        clean = len(lines) == 1 and not written
        return ("refused" if clean else "dirty"), err.strip()
    if p.returncode in (0, 3):
        partial = [w for w in written if ".tmp-" in w]
        return ("ok" if not partial else "dirty"), ""
    return "crash", "exit %d: %s" % (p.returncode, err.strip()[-300:])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("n", type=int, nargs="?", default=200)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=60)
    ap.add_argument("--out", default=None)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--foam", default=os.path.join(ROOT, "build", "bin", "foam"))
    a = ap.parse_args()
    seeds_dir = os.path.join(ROOT, "Testing", "Fuzz", "corpus", "vtp")
    seeds = [open(os.path.join(seeds_dir, f), "rb").read() for f in sorted(os.listdir(seeds_dir))]
    out = a.out or tempfile.mkdtemp(prefix="fuzz-commands-")
    os.makedirs(os.path.join(out, "mutants"), exist_ok=True)
    os.makedirs(os.path.join(out, "findings"), exist_ok=True)
    rng = random.Random(a.seed)
    jobs = []
    for k in range(a.n):
        path = os.path.join(out, "mutants", "m%06d.vtp" % k)
        with open(path, "wb") as f:
            f.write(mutate(rng.choice(seeds), rng))
        for c in COMMANDS:
            jobs.append((c, path))
    counts = {c: {} for c in COMMANDS}
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        results = pool.map(lambda j: (j, run(a.foam, j[0], j[1], a.timeout)), jobs)
        for k, ((c, path), (outcome, detail)) in enumerate(results, 1):
            counts[c][outcome] = counts[c].get(outcome, 0) + 1
            if k % (500 * len(COMMANDS)) == 0:
                bad = sum(counts[x].get(o, 0) for x in COMMANDS for o in ("crash", "hang", "dirty"))
                print("progress: %d of %d mutants, %d crash/hang/dirty" % (k // len(COMMANDS), a.n, bad),
                      file=sys.stderr, flush=True)
            if outcome in ("crash", "hang", "dirty"):
                keep = os.path.join(out, "findings", "%s-%s-%s" % (outcome, c, os.path.basename(path)))
                shutil.copy(path, keep)
                print("%s %s %s %s" % (outcome, c, keep, detail), file=sys.stderr)
    outcomes = ["refused", "ok", "crash", "hang", "dirty"]
    print("| command | mutants | " + " | ".join(outcomes) + " |")
    print("|---|---|" + "---|" * len(outcomes))
    for c in COMMANDS:
        print("| %s | %d | %s |" % (c, a.n, " | ".join(str(counts[c].get(o, 0)) for o in outcomes)))
    print("(mutants and findings in %s)" % out)
    bad = sum(counts[c].get(o, 0) for c in COMMANDS for o in ("crash", "hang", "dirty"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
