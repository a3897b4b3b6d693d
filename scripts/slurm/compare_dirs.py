#!/usr/bin/env python3
"""Compare two sweep directories file by file, timing fields aside.

Usage: compare_dirs.py DIR_A DIR_B

Used by scripts/slurm/ci-test.sh to check that a sweep run as a SLURM job array (and
analysed) holds the same files as the same sweep run locally. Python's standard library
only.

What is left out of the comparison is the same as in the golden-output test
(tests/cli/layout_outputs_unchanged.rs, `normalise`, `skipped`), ported here rule for rule:
  - files: `*.lock` (who held the directory) and any path naming `timing` (pictures of
    timings);
  - JSON: object keys naming seconds, timing, wall, rss, cpu, elapsed, threads, jobs,
    per_second, memory (read off the clock or the machine), at any depth;
  - CSV: the columns whose header names one of those;
  - Markdown: the `Stamp:` paragraph (commit and machine load), prose lines quoting wall or
    CPU time or the load, and table columns whose header names a time or a cost.
Every other byte is compared, after each directory's own absolute path is replaced by
`<dir>` in text files (the analysis names the directory it read). The two directories must
hold the same set of files.

Exit status: 0 when identical, 1 on any difference (each one printed), 2 on a usage error.
"""

import json
import os
import sys

VOLATILE = ["seconds", "timing", "wall", "rss", "cpu", "elapsed", "threads", "jobs",
            "per_second", "memory"]


def volatile_key(k):
    k = k.lower()
    return any(w in k for w in VOLATILE)


def strip_json(v):
    if isinstance(v, dict):
        return {k: strip_json(x) for k, x in v.items() if not volatile_key(k)}
    if isinstance(v, list):
        return [strip_json(x) for x in v]
    return v


def timing_header(cell):
    c = cell.lower()
    words = ["wall", "seconds", "cost", "µs", " ms", "cpu", "time (s)", " s"]
    return any(c.rstrip().endswith(w.strip()) or w in c for w in words)


def markdown_without_timings(text):
    i = text.find("\nStamp: crumble commit")
    if i >= 0:
        j = text.find("\n\n", i + 1)
        end = len(text) if j < 0 else j + 1
        text = text[: i + 1] + text[end + 1:]
    prose_words = ["wall", "seconds", "cpu", "µs", "load", " s ", " s.", " s,", " s)"]
    out = []
    drop = []
    in_table = False
    for line in text.splitlines():
        if line.startswith("|"):
            cells = line.strip("|").split("|")
            if not in_table:
                drop = [timing_header(c) for c in cells]
                in_table = True
            kept = ["" if (n < len(drop) and drop[n]) else c for n, c in enumerate(cells)]
            out.append("|".join(kept))
        else:
            in_table = False
            if not any(w in line.lower() for w in prose_words):
                out.append(line)
    return "\n".join(out)


def normalise(name, data):
    if name.endswith(".json"):
        return json.dumps(strip_json(json.loads(data)), sort_keys=True).encode()
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        return data
    if name.endswith(".csv"):
        lines = text.splitlines()
        if not lines:
            return b""
        keep = [not volatile_key(c) for c in lines[0].split(",")]
        picked = [",".join(c for c, k in zip(l.split(","), keep) if k) for l in lines]
        return "\n".join(picked).encode()
    if name.endswith(".md"):
        return markdown_without_timings(text).encode()
    return data


def skipped(rel):
    return rel.endswith(".lock") or "timing" in rel


def files(root):
    out = {}
    for d, _, names in os.walk(root):
        for n in names:
            p = os.path.join(d, n)
            rel = os.path.relpath(p, root)
            if not skipped(rel):
                out[rel] = p
    return out


def read_normalised(root, rel, path):
    data = open(path, "rb").read()
    try:
        data = data.decode("utf-8").replace(os.path.abspath(root), "<dir>").encode("utf-8")
    except UnicodeDecodeError:
        pass
    return normalise(os.path.basename(rel), data)


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    a, b = argv[1], argv[2]
    for d in (a, b):
        if not os.path.isdir(d):
            print(f"compare_dirs: {d} is not a directory", file=sys.stderr)
            return 2
    fa, fb = files(a), files(b)
    bad = 0
    for rel in sorted(set(fa) - set(fb)):
        print(f"  only in {a}: {rel}")
        bad += 1
    for rel in sorted(set(fb) - set(fa)):
        print(f"  only in {b}: {rel}")
        bad += 1
    common = sorted(set(fa) & set(fb))
    raw_equal = 0
    differ = 0
    for rel in common:
        na, nb = read_normalised(a, rel, fa[rel]), read_normalised(b, rel, fb[rel])
        if na != nb:
            print(f"  differs: {rel}")
            differ += 1
        elif open(fa[rel], "rb").read() == open(fb[rel], "rb").read():
            raw_equal += 1
    print(f"compared {len(common)} files of {a} and {b} ({raw_equal} identical to the byte, "
          f"{len(common) - raw_equal - differ} identical once timing fields are left out, "
          f"{differ} different; {bad} files in one directory only)")
    return 1 if bad or differ else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
