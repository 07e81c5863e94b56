"""Run every `sdpd` command of the docs' examples, shortened, and check every
`--set KEY=VALUE` they name.

    python3 tests/ci/docs_commands.py SDPD_BINARY FILE.md...

For each file, the fenced code blocks are read in order; a command is a line (with
its backslash continuations, the shell comment cut off, split at `;` and `&&`) that
starts with `sdpd` or is `cargo run ... -p sdpd-cli ... -- ARGS` (not an `--example`; run as
`sdpd ARGS`). Each file's commands run in order with `bash -c` in one scratch
folder, so that a trace or scene file written by one is there for the next:

- `run`, `resume` and `sweep` get `--steps 20` (replacing any step count), which
  `analyze` takes too;
- a scene file named but not written by an earlier command is written first with
  `sdpd scenes show chain-3d` (3D: `export lammps` takes it); the placeholder
  `SCENE` becomes `chain-3d`;
- `import` (of a LAMMPS run, which the docs check cannot make) runs as
  `import --help`, which checks the command's name;
- `recover X.part` gets the trace `X` cut to two thirds as its unfinished trace
  (and `X` removed, as after `kill -9`).

Then every `--set KEY=VALUE` written anywhere in the files (fenced or inline) must be
accepted by `sdpd check` of a 2D or a 3D preset. Any failure prints the file, line
and command, with the command's error, and the script exits 1.
"""

import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

STEPS = "20"
SHORTENED = {"run", "resume", "sweep"}
PLACEHOLDER = "chain-3d"


def blocks(path):
    """(line number, text) of each logical line inside fenced code blocks."""
    out = []
    inside = False
    pending = None
    for no, line in enumerate(open(path, encoding="utf-8").read().split("\n"), 1):
        if line.lstrip().startswith("```"):
            inside = not inside
            out.append((no, None))  # a block boundary
            continue
        if not inside:
            continue
        if pending:
            pending = (pending[0], pending[1] + " " + line.strip())
        else:
            pending = (no, line.strip())
        if pending[1].endswith("\\"):
            pending = (pending[0], pending[1][:-1].rstrip())
            continue
        out.append(pending)
        pending = None
    return out


def strip_comment(line):
    """The line without a trailing shell comment (` # ...`)."""
    m = re.search(r"(^|\s)#", line)
    return line[: m.start()].rstrip() if m else line


def commands(path):
    """(line number, block index, argv after `sdpd`, redirect) of each command."""
    found = []
    block = 0
    for no, line in blocks(path):
        if line is None:
            block += 1
            continue
        for part in re.split(r";|&&", strip_comment(line)):
            part = part.strip()
            redirect = ""
            m = re.search(r"\s(>.*)$", part)
            if m:
                part, redirect = part[: m.start()], m.group(1)
            try:
                words = shlex.split(part)
            except ValueError:
                continue
            if not words:
                continue
            if words[0] == "sdpd":
                found.append((no, block, words[1:], redirect))
            elif words[:2] == ["cargo", "run"] and "sdpd-cli" in words and "--" in words and "--example" not in words:
                found.append((no, block, words[words.index("--") + 1 :], redirect))
    return found


def set_steps(argv, steps):
    out = []
    skip = False
    for a in argv:
        if skip:
            skip = False
            continue
        if a == "--steps":
            skip = True
            continue
        out.append(a)
    return out + ["--steps", steps]


def shorten(cmds):
    """The commands as run: step counts, placeholders."""
    out = []
    for no, _, argv, redirect in cmds:
        argv = [PLACEHOLDER if a == "SCENE" else a for a in argv]
        if argv[:1] == ["import"]:
            argv = ["import", "--help"]
        if argv[:1] and argv[0] in SHORTENED and "--help" not in argv:
            argv = set_steps(argv, STEPS)
        out.append((no, argv, redirect))
    return out


def quote(word):
    """The word for bash: quoted, except a glob (`runs/*.mcap`), left to expand."""
    return word if re.fullmatch(r"[\w./*-]+", word) and "*" in word else shlex.quote(word)


def prepare(argv, work, sdpd, written):
    """Write what a command needs that the docs leave to the reader."""
    for a in argv[1:]:
        if a.endswith(".toml") and a not in written and not os.path.exists(os.path.join(work, a)):
            with open(os.path.join(work, a), "w", encoding="utf-8") as f:
                subprocess.run([sdpd, "scenes", "show", PLACEHOLDER], stdout=f, check=True)
    if argv[:1] == ["recover"] and len(argv) > 1 and argv[1].endswith(".part"):
        part = os.path.join(work, argv[1])
        whole = part[: -len(".part")]
        if not os.path.exists(part) and os.path.exists(whole):
            # As a run killed with -9 leaves it: the unfinished trace only.
            data = open(whole, "rb").read()
            open(part, "wb").write(data[: 2 * len(data) // 3])
            os.remove(whole)


def run_file(path, sdpd, bindir):
    failures = 0
    work = tempfile.mkdtemp(prefix="sdpd-docs-")
    env = dict(os.environ, PATH=bindir + os.pathsep + os.environ["PATH"])
    written = set()
    try:
        for no, argv, redirect in shorten(commands(path)):
            prepare(argv, work, sdpd, written)
            line = "sdpd " + " ".join(quote(a) for a in argv) + (" " + redirect if redirect else "")
            t0 = time.monotonic()
            r = subprocess.run(["bash", "-c", line], cwd=work, env=env, capture_output=True, text=True)
            secs = time.monotonic() - t0
            if redirect.startswith(">"):
                written.add(redirect.lstrip(">").strip())
            if r.returncode != 0:
                failures += 1
                err = (r.stderr.strip() or r.stdout.strip()).split("\n")[-3:]
                print(f"FAIL {path}:{no}: {line}\n     exit {r.returncode}: " + "\n     ".join(err))
            else:
                print(f"ok   {path}:{no}: {line}  ({secs:.1f} s)")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return failures


def set_keys(paths):
    """Every `--set KEY=VALUE` in the files, fenced or inline, with its place."""
    keys = {}
    for path in paths:
        for no, line in enumerate(open(path, encoding="utf-8").read().split("\n"), 1):
            for m in re.finditer(r"--set[ =]([a-z_]+\.[a-z_0-9.]+=[^\s`|\\]+)", line):
                if not m.group(1).endswith("=..."):  # prose: "a later --set time.dt=..."
                    keys.setdefault(m.group(1), f"{path}:{no}")
    return keys


def check_keys(paths, sdpd):
    failures = 0
    work = tempfile.mkdtemp(prefix="sdpd-docs-keys-")
    try:
        for kv, place in sorted(set_keys(paths).items()):
            errors = []
            for preset in ("rpf-2d", "chain-3d"):
                r = subprocess.run(
                    [sdpd, "check", preset, "--set", kv, "--trial-steps", "0"],
                    cwd=work, capture_output=True, text=True,
                )
                if r.returncode == 0:
                    break
                errors.append(f"{preset}: " + (r.stderr.strip().split("\n") or [""])[-1])
            else:
                failures += 1
                print(f"FAIL {place}: --set {kv} refused\n     " + "\n     ".join(errors))
                continue
            print(f"ok   {place}: --set {kv}")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return failures


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    sdpd = os.path.abspath(sys.argv[1])
    paths = sys.argv[2:]
    failures = 0
    for path in paths:
        failures += run_file(path, sdpd, os.path.dirname(sdpd))
    failures += check_keys(paths, sdpd)
    if failures:
        print(f"{failures} documented command(s) or key(s) failed")
        return 1
    print("every documented command and --set key works")
    return 0


if __name__ == "__main__":
    sys.exit(main())
