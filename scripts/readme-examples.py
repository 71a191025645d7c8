#!/usr/bin/env python3
"""Runs README.md's example blocks and checks (--check) or rewrites (--update) their outputs.

Usage: scripts/readme-examples.py --check|--update [--refresh] --build DIR [--only NAME]
                                  [--readme FILE] [--keep]

Markup. An example block is a fenced block (```) right after an HTML comment that names it:

    <!-- example: NAME -->                      (no options)
    <!-- example: NAME                          (options, one `key: value` a line)
    from: OTHER
    setup: SHELL COMMAND
    -->

Inside the block, a line `$ COMMAND` starts a command (a trailing `\\` continues it on the next
line); the lines up to the next `$` line are what it prints (stdout and stderr together, as a
terminal shows them: stdout line-buffered through stdbuf). A `# ... exit N ...` comment on the
command's last line is the exit code it must return (default 0). A line that starts with `...`
stands for any number of output lines (none included), and `...` inside a line for any text:
the elisions are the author's and stay.

Every block runs in a fresh temporary directory with the repository's data/ reachable as `data/`
(a symlink) and pneumo, pneumo-rig and pneumo-run of --build DIR first on PATH; its commands run
in order through bash. Options:

    from: OTHER        start in a copy of block OTHER's directory as OTHER left it (OTHER comes
                       first in the README; --only runs it too, unchecked)
    setup: COMMAND     a command run before the shown ones, its output not shown (repeatable;
                       it must exit 0). A comment cannot hold `-->`.
    skip: REASON       the block is not run (the reason is printed)
    skip-command: PREFIX | REASON
                       shown commands that start with PREFIX are not run; their output stays
    rtol: X, atol: Y   number tolerances for this block (default rtol 1e-3, atol 1e-12)
    time: REGEX        numbers inside a match of REGEX are wall times (repeatable)
    vary: REGEX        text matching REGEX may differ, if the output matches REGEX there too
                       (random key ids); the README keeps its text

Comparison, line by line (trailing blanks ignored): text must match exactly, except that a run of
two or more spaces (column padding) matches any run of spaces. Numbers (a decimal token not glued
to a letter, so hex digests stay text) match when |a - b| <= rtol max(|a|, |b|) + atol + half a
unit in the last printed digit of each (both were rounded when printed); two integers (no `.`, no
exponent: counts, seeds, exit codes) must be equal. Wall times are ignored: by default a number
followed by ` s` that ends a line after a comma (the `..., 1.56 s` that identify, tune and
validate print last) and every number in microseconds (` us`: host timings of the loop), plus the
block's `time:` regexes.

--check runs every block and exits 1 with a diff per block whose output or exit code no longer
matches (or when a block with `$` commands has no markup). --update writes what the commands now
print into the README: the lines that still match are kept as written (so wall times and the
last digits do not churn), the others replaced, elisions kept; --refresh rewrites every line that
is not elided. The README is replaced atomically (a temporary file, then a rename), and only when
every block ran. An exit code that changed is reported, never rewritten (the comment is prose).
"""

import argparse
import difflib
import os
import re
import shutil
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_RTOL = 1e-3
DEFAULT_ATOL = 1e-12
DEFAULT_TIMES = [r", [-+0-9.eE]+ s$", r"[-+0-9.eE]+ us\b"]
COMMAND_TIMEOUT_S = 900
# stdout line-buffered, as on a terminal, so that it interleaves with stderr as a reader sees it
# (a pty would also turn on validate's progress line); stdbuf's LD_PRELOAD reaches every child.
LINE_BUFFERED = ["stdbuf", "-oL", "-eL"] if shutil.which("stdbuf") else []

NUMBER = r"(?<![\w.])[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?(?![\w]|\.\d)"
NUMBER_RE = re.compile(NUMBER)
EXIT_RE = re.compile(r"#.*\bexit (\d+)\b")
MARKER_RE = re.compile(r"^<!--\s*example:\s*(\S+)\s*(-->)?\s*$")


class ReadmeError(Exception):
    pass


# ---------------------------------------------------------------- parsing


class Command:
    def __init__(self, lines, output):
        self.lines = lines  # the README's lines of the command, `$ ` included
        self.output = output  # the README's output lines
        self.text = "\n".join(line[2:] if i == 0 else line for i, line in enumerate(lines))
        m = EXIT_RE.search(lines[-1])
        self.exit_code = int(m.group(1)) if m else 0


class Block:
    def __init__(self, name, options, start, end, body, marker_line):
        self.name = name
        self.options = options  # list of (key, value)
        self.start = start  # index of the opening fence
        self.end = end  # index of the closing fence
        self.marker_line = marker_line
        self.commands = parse_commands(body, start + 2)
        self.skip = self.option("skip")
        self.source = self.option("from")
        self.setup = [v for k, v in options if k == "setup"]
        self.rtol = float(self.option("rtol") or DEFAULT_RTOL)
        self.atol = float(self.option("atol") or DEFAULT_ATOL)
        self.times = DEFAULT_TIMES + [v for k, v in options if k == "time"]
        self.vary = [v for k, v in options if k == "vary"]
        self.skip_commands = []
        for k, v in options:
            if k == "skip-command":
                prefix, sep, reason = v.partition("|")
                if not sep or not reason.strip():
                    raise ReadmeError(f"line {marker_line}: skip-command: needs `PREFIX | REASON`")
                self.skip_commands.append((prefix.strip(), reason.strip()))

    def option(self, key):
        values = [v for k, v in self.options if k == key]
        return values[-1] if values else None


def parse_commands(body, first_line_number):
    commands, i = [], 0
    if body and not body[0].startswith("$ "):
        raise ReadmeError(f"line {first_line_number}: an example block must start with a `$ ` command")
    while i < len(body):
        lines = [body[i]]
        while lines[-1].endswith("\\") and i + 1 < len(body):
            i += 1
            lines.append(body[i])
        i += 1
        output = []
        while i < len(body) and not body[i].startswith("$ "):
            output.append(body[i])
            i += 1
        commands.append(Command(lines, output))
    return commands


OPTION_KEYS = {"from", "setup", "skip", "skip-command", "rtol", "atol", "time", "vary"}


def parse_readme(lines, path):
    """The marked blocks; an unmarked fenced block that starts with `$ ` is an error."""
    blocks, i, names = [], 0, set()
    pending = None  # (name, options, marker line number)
    while i < len(lines):
        line = lines[i]
        m = MARKER_RE.match(line)
        if m:
            name, options, marker_line = m.group(1), [], i + 1
            if not m.group(2):
                i += 1
                while i < len(lines) and lines[i].strip() != "-->":
                    key, sep, value = lines[i].partition(":")
                    if not sep or key.strip() not in OPTION_KEYS:
                        raise ReadmeError(f"{path}:{i + 1}: example {name}: not an option "
                                          f"({', '.join(sorted(OPTION_KEYS))}): {lines[i]!r}")
                    options.append((key.strip(), value.strip()))
                    i += 1
                if i == len(lines):
                    raise ReadmeError(f"{path}:{marker_line}: example {name}: comment not closed by `-->`")
            if name in names:
                raise ReadmeError(f"{path}:{marker_line}: example {name} twice")
            names.add(name)
            pending = (name, options, marker_line)
            i += 1
            continue
        if line.startswith("```"):
            start = i
            i += 1
            while i < len(lines) and lines[i].rstrip() != "```":
                i += 1
            if i == len(lines):
                raise ReadmeError(f"{path}:{start + 1}: fenced block not closed")
            body = lines[start + 1:i]
            if pending:
                try:
                    block = Block(pending[0], pending[1], start, i, body, pending[2])
                except ReadmeError as e:
                    raise ReadmeError(f"{path}: {e}") from None
                if block.source and block.source not in [b.name for b in blocks]:
                    raise ReadmeError(f"{path}:{pending[2]}: example {block.name}: from: "
                                      f"{block.source} is not an example above it")
                blocks.append(block)
                pending = None
            elif body and body[0].startswith("$ "):
                raise ReadmeError(f"{path}:{start + 1}: an example block without an "
                                  "`<!-- example: NAME -->` line before it")
            i += 1
            continue
        if pending and line.strip():
            raise ReadmeError(f"{path}:{pending[2]}: example {pending[0]}: no fenced block right after it")
        i += 1
    return blocks


# ---------------------------------------------------------------- comparison


def is_elision(line):
    return line.lstrip().startswith("...")


def last_digit_unit(token):
    """Half-ulp source: the unit of the token's last printed digit (0 for an integer)."""
    mantissa, _, exponent = token.lower().partition("e")
    if "." not in mantissa and not exponent:
        return 0.0
    decimals = len(mantissa.partition(".")[2])
    return 10.0 ** (int(exponent or 0) - decimals)


def numbers_match(expected, actual, rtol, atol):
    a, b = float(expected), float(actual)
    if last_digit_unit(expected) == 0.0 and last_digit_unit(actual) == 0.0:
        return a == b
    slack = (last_digit_unit(expected) + last_digit_unit(actual)) / 2
    return abs(a - b) <= rtol * max(abs(a), abs(b)) + atol + slack


class LinePattern:
    """The README's line as a regex: numbers captured, times and `...` free, vary regexes kept."""

    def __init__(self, line, block):
        line = line.rstrip()
        spans = []  # (start, end, kind, regex)
        for rx in block.vary:
            spans += [(m.start(), m.end(), "vary", rx) for m in re.finditer(rx, line)]
        for m in re.finditer(r"\.\.\.", line):
            spans.append((m.start(), m.end(), "any", None))
        time_regions = [m.span() for rx in block.times for m in re.finditer(rx, line)]
        for m in NUMBER_RE.finditer(line):
            timed = any(s <= m.start() and m.end() <= e for s, e in time_regions)
            spans.append((m.start(), m.end(), "time" if timed else "number", m.group()))
        spans.sort(key=lambda s: (s[0], -s[1]))
        parts, self.numbers, pos = [], [], 0
        for start, end, kind, value in spans:
            if start < pos:
                continue  # inside an earlier span (a number inside a vary match)
            parts.append(literal(line[pos:start]))
            if kind == "vary":
                parts.append(f"(?:{value})")
            elif kind == "any":
                parts.append(".*?")
            else:
                parts.append(f"({NUMBER})")
                self.numbers.append(None if kind == "time" else value)
            pos = end
        parts.append(literal(line[pos:]))
        self.regex = re.compile("".join(parts))
        self.rtol, self.atol = block.rtol, block.atol

    def matches(self, actual):
        m = self.regex.fullmatch(actual.rstrip())
        if not m:
            return False
        return all(e is None or numbers_match(e, a, self.rtol, self.atol)
                   for e, a in zip(self.numbers, m.groups()))


def literal(text):
    return "".join(" +" if re.fullmatch(r" {2,}", piece) else re.escape(piece)
                   for piece in re.split(r"( {2,})", text) if piece)


def align(expected, actual, block, refresh=False):
    """(matches, new lines): the README's output lines against what a command printed.

    The new lines keep every elision and, unless refresh, every README line that still matches;
    the rest is what the command printed, by a least-edits alignment.
    """
    patterns = [None if is_elision(e) else LinePattern(e, block) for e in expected]
    n, m = len(expected), len(actual)
    ok = [[patterns[i] is not None and patterns[i].matches(actual[j]) for j in range(m)]
          for i in range(n)]
    INF = float("inf")
    # Keeping README lines comes first: a README line left unmatched (replaced or gone) costs
    # more than any number of printed lines put in, so an elision cannot swallow a line that
    # matches; elisions absorb printed lines for nothing.
    unmatched = n + m + 1
    # cost[i][j]: the cheapest alignment of expected[i:] with actual[j:]
    cost = [[INF] * (m + 1) for _ in range(n + 1)]
    cost[n][m] = 0
    for j in range(m - 1, -1, -1):
        cost[n][j] = cost[n][j + 1] + 1
    for i in range(n - 1, -1, -1):
        for j in range(m, -1, -1):
            if patterns[i] is None:
                best = cost[i + 1][j]
                if j < m:
                    best = min(best, cost[i][j + 1])
            else:
                best = cost[i + 1][j] + unmatched  # a README line gone
                if j < m:
                    best = min(best, cost[i + 1][j + 1] + (0 if ok[i][j] else unmatched),
                               cost[i][j + 1] + 1)
            cost[i][j] = best
    new, i, j = [], 0, 0
    while i < n or j < m:
        if i < n and patterns[i] is None:
            if cost[i][j] == cost[i + 1][j]:
                new.append(expected[i])
                i += 1
            else:
                j += 1  # absorbed by the elision
        elif i < n and j < m and cost[i][j] == cost[i + 1][j + 1] + (0 if ok[i][j] else unmatched):
            new.append(expected[i] if ok[i][j] and not refresh else actual[j])
            i, j = i + 1, j + 1
        elif j < m and cost[i][j] == cost[i][j + 1] + 1:
            new.append(actual[j])
            j += 1
        else:
            i += 1
    return cost[0][0] == 0, new


# ---------------------------------------------------------------- running


def find_programs(build):
    dirs = []
    for program in ("pneumo", "pneumo-rig", "pneumo-run"):
        for candidate in (os.path.join(build, "apps"), os.path.join(build, "bin"), build):
            if os.access(os.path.join(candidate, program), os.X_OK):
                dirs.append(candidate)
                break
        else:
            raise ReadmeError(f"--build {build}: no {program} in {build}/apps, {build}/bin or {build}")
    return list(dict.fromkeys(dirs))


def run_shell(command, cwd, env):
    try:
        r = subprocess.run(LINE_BUFFERED + ["bash", "-c", command], cwd=cwd, env=env,
                           stdin=subprocess.DEVNULL,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           timeout=COMMAND_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        return None, [f"(timed out after {COMMAND_TIMEOUT_S} s)"]
    text = r.stdout.decode("utf-8", errors="replace")
    return r.returncode, text.splitlines()


class Result:
    def __init__(self, block):
        self.block = block
        self.problems = []  # strings
        self.new_lines = None  # the block's new body
        self.matches = True


def run_block(block, workdirs, env, refresh):
    result = Result(block)
    workdir = tempfile.mkdtemp(prefix=f"readme-{block.name}-")
    if block.source:
        shutil.rmtree(workdir)
        shutil.copytree(workdirs[block.source], workdir, symlinks=True)
    else:
        os.symlink(os.path.join(REPO, "data"), os.path.join(workdir, "data"))
    workdirs[block.name] = workdir
    for command in block.setup:
        code, out = run_shell(command, workdir, env)
        if code != 0:
            result.matches = False
            result.problems.append(f"setup `{command}` exited {code}:\n" + "\n".join(out))
            return result
    body = []
    for command in block.commands:
        body += command.lines
        skipped = [reason for prefix, reason in block.skip_commands if command.text.startswith(prefix)]
        if skipped:
            body += command.output
            continue
        code, out = run_shell(command.text, workdir, env)
        matches, new = align(command.output, out, block, refresh)
        body += new
        if code != command.exit_code:
            result.matches = False
            result.problems.append(f"`{command.lines[0][2:]}` exited {code}, the README says "
                                   f"{command.exit_code} (edit its `# exit N` by hand)")
        if not matches:
            result.matches = False
            _, fresh = align(command.output, out, block, refresh=False)
            diff = difflib.unified_diff(command.output, fresh, "README", "now", lineterm="", n=2)
            result.problems.append(f"`{command.lines[0][2:]}` prints otherwise:\n" + "\n".join(diff))
    result.new_lines = body
    return result


def needed(blocks, only):
    by_name = {b.name: b for b in blocks}
    if only not in by_name:
        raise ReadmeError(f"--only {only}: no such example (there are: {', '.join(by_name)})")
    chain, name = set(), only
    while name:
        chain.add(name)
        name = by_name[name].source
    return chain


def write_atomically(path, text):
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".readme-examples.", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, os.stat(path).st_mode & 0o7777)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    mode = parser.add_mutually_exclusive_group(required=True)
    mode.add_argument("--check", action="store_true", help="exit 1 when an output no longer matches")
    mode.add_argument("--update", action="store_true", help="write the current outputs into the README")
    parser.add_argument("--refresh", action="store_true",
                        help="with --update: rewrite lines that still match too (wall times, last digits)")
    parser.add_argument("--build", required=True, help="the build directory holding the programs")
    parser.add_argument("--only", help="run this example alone (and those it starts from)")
    parser.add_argument("--readme", default=os.path.join(REPO, "README.md"), help="default: the repository's")
    parser.add_argument("--keep", action="store_true", help="keep the blocks' directories (printed)")
    args = parser.parse_args()
    try:
        with open(args.readme, encoding="utf-8") as f:
            text = f.read()
        lines = text.split("\n")
        blocks = parse_readme(lines, args.readme)
        env = dict(os.environ)
        env["PATH"] = os.pathsep.join([os.path.abspath(d) for d in find_programs(args.build)]
                                      + [env.get("PATH", "")])
        chain = needed(blocks, args.only) if args.only else None
    except (ReadmeError, OSError) as e:
        print(f"readme-examples: {e}", file=sys.stderr)
        return 2

    workdirs, results, failed = {}, [], 0
    try:
        for block in blocks:
            if chain is not None and block.name not in chain:
                continue
            if block.skip:
                print(f"skip  {block.name}: {block.skip}")
                continue
            result = run_block(block, workdirs, env, args.refresh)
            if chain is not None and block.name != args.only:
                continue  # run for its directory only
            results.append(result)
            for command in block.commands:
                for prefix, reason in block.skip_commands:
                    if command.text.startswith(prefix):
                        print(f"      {block.name}: not run: `{prefix}`: {reason}")
            if result.matches:
                print(f"ok    {block.name}")
            else:
                failed += 1
                print(f"FAIL  {block.name} (README line {block.start + 1})")
                for problem in result.problems:
                    print("  " + problem.replace("\n", "\n  "))
    finally:
        if args.keep:
            for name, d in workdirs.items():
                print(f"kept  {name}: {d}")
        else:
            for d in workdirs.values():
                shutil.rmtree(d, ignore_errors=True)

    if args.update:
        if any(r.new_lines is None for r in results):
            print(f"not updated: a block's setup failed ({args.readme} is as it was)")
            return 1
        exit_problems = [r for r in results
                         if any("exited" in p and "README says" in p for p in r.problems)]
        for result in sorted(results, key=lambda r: -r.block.start):
            if result.new_lines is not None:
                lines[result.block.start + 1:result.block.end] = result.new_lines
        new_text = "\n".join(lines)
        if new_text != text:
            write_atomically(args.readme, new_text)
            print(f"updated {args.readme}")
        return 1 if exit_problems else 0
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
