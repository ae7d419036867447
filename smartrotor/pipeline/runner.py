"""``make run``: the workflow for a person -- a readable console, resume, a summary.

``python -m smartrotor.pipeline.runner [--cores N] [--strict] [-- SNAKEMAKE ARGS]``, from the
project root (the folder with the ``Snakefile``):

1. **Resume.**  A lock left by a run that died (SIGKILL, power loss) is removed when no live
   Snakemake process works in this folder; ``--rerun-incomplete`` reruns the jobs a killed
   run left unfinished (every output is written atomically, so no half-written file stands in
   for a result).  The user never types a Snakemake flag.  A run started while another works
   in the folder stops at once (exit 2), touching nothing.  Without Snakemake's records of
   earlier runs (``.snakemake`` deleted, outputs copied from elsewhere) every output is made
   again: only those records tell a replaced raw file from an unchanged one.
2. **A readable run.**  Snakemake's own output goes to ``data/processed/logs/run-<time>.log``;
   the console shows one line per stage with its progress (``records ingested 14/26``), then
   the summary of :func:`smartrotor.pipeline.summary.run_summary`.
3. **Exit status.**  0 when the pipeline ran (bad records and failed campaigns are results,
   listed in the summary); with ``--strict`` (``make run STRICT=1``) 3 when any record or
   campaign failed; 1 when a job failed unexpectedly (an internal error, see the log).
"""

from __future__ import annotations

import argparse
import base64
import datetime as _dt
import json
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

#: rule -> what its progress line counts, in the order of the flow
STAGES = (
    ("check_campaign", "campaigns checked"),
    ("ingest_record", "records ingested"),
    ("process_campaign", "campaign tables"),
    ("identify_campaign", "campaigns identified"),
    ("predict_campaign", "campaigns predicted"),
    ("curves_campaign", "model curves"),
    ("report_campaign", "campaign pages"),
    ("validate_rotor", "rotors validated"),
    ("report_index", "index"),
)
_LABEL = dict(STAGES)
#: run logs kept in data/processed/logs (the oldest are removed)
KEEP_LOGS = 10
_STATS = re.compile(r"^(\w+)\s+(\d+)$")
_DONE = re.compile(r"Finished jobid: \d+ \(Rule: (\w+)\)")
_ERROR = re.compile(r"^Error in rule (\w+):")
#: Snakemake's own exceptions while planning the jobs (``PeriodicWildcardError in rule x in
#: file ...``, ``MissingInputException in rule ...``): the jobs concerned never run, and with
#: ``--keep-going`` Snakemake may still exit 0
_PLANNING = re.compile(r"^(\w+(?:Error|Exception)) in (?:rule (\w+)|file|line)")


def _snakemake() -> str:
    exe = Path(sys.executable).with_name("snakemake")
    return str(exe) if exe.exists() else (shutil.which("snakemake") or "snakemake")


def _live_snakemake_here(root: Path) -> bool:
    """Tell whether a Snakemake process (not us) runs with ``root`` as its working folder."""
    me = os.getpid()
    proc = Path("/proc")
    if not proc.is_dir():          # not Linux: assume it might, never unlock
        return True
    for entry in proc.iterdir():
        if not entry.name.isdigit() or int(entry.name) == me:
            continue
        try:
            cmd = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="ignore")
            cwd = os.readlink(entry / "cwd")
        except OSError:
            continue
        if "snakemake" in cmd and "smartrotor.pipeline.runner" not in cmd \
                and Path(cwd).resolve() == root.resolve():
            return True
    return False


def run_in_progress(root: Path) -> bool:
    """Tell whether another run holds this folder: a Snakemake lock and a live Snakemake in it.

    A second run must not start then: it would delete the first run's temporary files (their
    atomic writes fail) and Snakemake would refuse it with a lock error.
    """
    locks = root / ".snakemake" / "locks"
    return locks.is_dir() and any(locks.iterdir()) and _live_snakemake_here(root)


def has_run_records(root: Path, processed: Path) -> bool:
    """Tell whether Snakemake knows how the outputs in ``processed`` were made.

    Its records (``.snakemake/metadata``) hold the parameters of every job, among them the size
    and time of each raw file (``workflow/rules/common.smk``); without them it can only compare
    modification times, and a record replaced by an older file, or removed, would leave its old
    outputs standing.  True when there are records, or no outputs to judge.
    """
    metadata = root / ".snakemake" / "metadata"
    if metadata.is_dir() and any(metadata.iterdir()):
        return True
    return not (processed.is_dir() and any(processed.glob("*/status.json")))


def metadata_record(root: Path, output: str | Path) -> Path:
    """Where Snakemake keeps its record of how ``output`` was made.

    Snakemake's file persistence: the URL-safe base64 of the path as the rules name it, cut
    into folder names at the file system's name limit (the leading parts marked ``@``).
    """
    meta = root / ".snakemake" / "metadata"
    try:
        max_len = os.pathconf(meta if meta.is_dir() else root, "PC_NAME_MAX") or 255
    except (OSError, ValueError):
        max_len = 255
    b64 = base64.urlsafe_b64encode(str(output).encode()).decode()
    parts = [b64[i:i + max_len - 1] for i in range(0, len(b64), max_len - 1)]
    return meta.joinpath(*["@" + s for s in parts[:-1]], parts[-1])


def _unreadable(path: Path) -> str:
    """Why a processed file cannot be read back ("" when it can): HDF5 records, JSON files."""
    try:
        if path.suffix == ".h5":
            import h5py

            with h5py.File(path, "r") as h5:
                if "channels" not in h5 or "status" not in h5.attrs:
                    return "not a calibrated record of this layout (no channels or status)"
        elif path.suffix == ".json":
            data = json.loads(path.read_text(encoding="utf8"))
            if not (isinstance(data, dict) and data.get("status") in ("ok", "failed")):
                return "not a summary of this layout (no status ok/failed)"
    except (OSError, ValueError) as exc:
        return f"unreadable ({str(exc).splitlines()[0] if str(exc) else type(exc).__name__})"
    return ""


def outputs_to_remake(root: Path, layout, entries) -> list[tuple[Path, str]]:
    """List the outputs (with why) of the campaigns in data/raw that cannot be vouched for.

    Snakemake reruns a job when an input is newer or a param (the raw files' size and time)
    differs from its record of the job; an output it holds no record of -- a processed folder
    copied in, or renamed along with its campaign folder -- it would keep whatever raw file it
    was made from.  A calibrated record or summary that cannot be read back (truncated, from
    another layout) would stop the jobs that read it.  Both are made again (``--forcerun``,
    with everything that depends on them).
    """
    from smartrotor.pipeline.campaigns import usable_name

    found: list[tuple[Path, str]] = []
    for entry in entries:
        if not usable_name(entry.name) or not layout.out(entry.name).is_dir():
            continue
        c = entry.name
        outputs = [layout.status(c)]
        if entry.ok:
            outputs += [p for r in sorted(entry.runs)
                        for p in (layout.record_h5(c, r), layout.record_summary(c, r))]
            outputs += [layout.test_points(c), layout.ringdowns(c), layout.identified(c),
                        layout.identification_points(c), layout.predictions(c),
                        layout.curves(c), layout.page(c)]
        for path in outputs:
            if not path.is_file():
                continue                   # missing: Snakemake makes it anyway
            if not metadata_record(root, path).is_file():
                found.append((path, "no record of how it was made (copied or renamed in?)"))
            elif path.suffix in (".h5", ".json"):
                why = _unreadable(path)
                if why:
                    found.append((path, why))
    return found


def unwritable_outputs(layout, entries) -> list[Path]:
    """Folders and files the run writes that it cannot write (read-only mount, permissions).

    The run's log, the campaigns' outputs and the report: ``data/processed`` and ``reports``
    with what is in them for the campaigns in data/raw (the folders of campaigns that are gone
    are never written).  A read-only ``reports/`` stopped Snakemake before any job
    (ProtectedOutputException, reported as an internal error), a read-only ``data/processed``
    was a traceback opening the log.
    """
    def writable(path: Path) -> bool:
        return os.access(path, os.W_OK | (os.X_OK if path.is_dir() else 0))

    trees = [layout.processed / "logs", layout.processed / "_rotors", layout.reports / "figures"]
    trees += [layout.out(e.name) for e in entries]
    trees += [layout.figures(e.name) for e in entries]
    bad: list[Path] = []
    for top in (layout.processed, layout.reports):
        existing = top
        while not existing.exists() and existing != existing.parent:
            existing = existing.parent      # the folder that will hold it
        if not writable(existing):
            bad.append(existing)
    files = [layout.identified_all, layout.index, *(layout.page(e.name) for e in entries)]
    for tree in trees:
        if tree.is_dir():
            for folder, _dirs, names in os.walk(tree):
                if not writable(Path(folder)):
                    bad.append(Path(folder))
                files += [Path(folder) / n for n in names if not n.startswith(".")]
    bad += [f for f in files if f.is_file() and not writable(f)]
    return sorted(set(bad))


def release_stale_lock(root: Path) -> bool:
    """Remove the lock of a dead run (``snakemake --unlock``); True if there was one.

    Parameters
    ----------
    root : path
        The project root.
    """
    locks = root / ".snakemake" / "locks"
    if not locks.is_dir() or not any(locks.iterdir()):
        return False
    if _live_snakemake_here(root):
        return False
    subprocess.run([_snakemake(), "--unlock", "--cores", "1"], cwd=root,
                   capture_output=True, text=True, check=False)
    return True


def remove_stale_temporaries(*folders: Path) -> int:
    """Delete the temporary files of atomic writes a killed job left (``.<name>.*.tmp``)."""
    n = 0
    for folder in folders:
        if folder.is_dir():
            for tmp in folder.rglob(".*.tmp"):
                tmp.unlink(missing_ok=True)
                n += 1
    return n


class Progress:
    """Stage lines from Snakemake's output: totals from its job table, a count per finish."""

    def __init__(self, stream=None) -> None:
        self.stream = stream or sys.stdout
        self.tty = self.stream.isatty()
        self.total: dict[str, int] = {}
        self.done: dict[str, int] = {}
        self.errors: list[str] = []
        self._in_stats = False
        self._current: str | None = None
        self.nothing_to_do = False

    def feed(self, line: str) -> None:
        """Take one line of Snakemake's output."""
        text = line.strip()
        if text.startswith("Job stats:"):
            self._in_stats = True
            return
        if self._in_stats:
            m = _STATS.match(text)
            if m and m.group(1) not in ("job", "total"):
                self.total[m.group(1)] = self.total.get(m.group(1), 0) + int(m.group(2))
            elif text.startswith("total"):
                self._in_stats = False
            return
        if "Nothing to be done" in text:
            self.nothing_to_do = True
        m = _DONE.search(text)
        if m:
            self._finished(m.group(1))
        m = _ERROR.match(text)
        if m:
            self.errors.append(m.group(1))
        m = _PLANNING.match(text)
        if m:
            self.errors.append(f"{m.group(2) or 'the workflow'} ({m.group(1)})")

    def _finished(self, rule: str) -> None:
        if rule not in _LABEL:
            return
        self.done[rule] = self.done.get(rule, 0) + 1
        n, total = self.done[rule], self.total.get(rule, self.done[rule])
        line = f"  {_LABEL[rule]} {n}/{total}"
        if self.tty:
            if self._current not in (None, rule):
                self.stream.write("\n")
            self.stream.write("\r" + line)
            if n >= total:
                self.stream.write("\n")
                self._current = None
            else:
                self._current = rule
        elif n >= total or (total >= 8 and n % max(1, total // 4) == 0):
            self.stream.write(line + "\n")
        self.stream.flush()

    def close(self) -> None:
        """End an unfinished stage line (a terminal)."""
        if self.tty and self._current is not None:
            self.stream.write("\n")
            self._current = None


class _PipeSafe:
    """Standard output that goes quiet when its reader leaves (``make run | head``).

    The run goes on to its end and returns its exit status; only what it would print after the
    reader left is lost.  Without this, the first line printed after ``head`` exited was a
    BrokenPipeError traceback that killed the runner while Snakemake went on working in the
    folder, so the next run found "another run in progress".
    """

    def __init__(self, stream) -> None:
        self._stream = stream
        self._gone = False

    def write(self, text: str) -> int:
        if not self._gone:
            try:
                return self._stream.write(text)
            except BrokenPipeError:
                self._leave()
        return len(text)

    def flush(self) -> None:
        if not self._gone:
            try:
                self._stream.flush()
            except BrokenPipeError:
                self._leave()

    def _leave(self) -> None:
        self._gone = True
        try:   # the interpreter's own flush at exit would raise again
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, self._stream.fileno())
            os.close(devnull)
        except (OSError, ValueError, AttributeError):
            pass

    def __getattr__(self, name: str):
        return getattr(self._stream, name)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the workflow; return the exit status (see the module docstring)."""
    stdout = sys.stdout
    sys.stdout = _PipeSafe(stdout)
    try:
        return _main(argv)
    finally:
        sys.stdout = stdout


def _main(argv: Sequence[str] | None) -> int:
    parser = argparse.ArgumentParser(prog="python -m smartrotor.pipeline.runner",
                                     description="Run the smartrotor workflow (make run).")
    parser.add_argument("--cores", type=int, default=2, help="cores for local jobs (default 2)")
    parser.add_argument("--strict", action="store_true",
                        help="exit 3 when any record or campaign failed")
    parser.add_argument("snakemake_args", nargs="*",
                        help="further Snakemake arguments (after --)")
    args = parser.parse_args(argv)
    root = Path.cwd()
    if not (root / "Snakefile").is_file():
        print(f"smartrotor run: error: no Snakefile in {root} (run from the project root)",
              file=sys.stderr)
        return 2
    import yaml

    from smartrotor.pipeline.campaigns import Layout, campaign_table
    from smartrotor.pipeline.summary import run_summary

    config = yaml.safe_load((root / "config" / "config.yaml").read_text(encoding="utf8"))
    layout = Layout(config["raw_dir"], config["processed_dir"], config["reports_dir"])
    if run_in_progress(root):
        print(f"smartrotor run: another run is in progress in {root} (a Snakemake process works "
              "in this folder); wait for it to finish, then run again", file=sys.stderr)
        return 2
    entries = campaign_table(layout.raw)
    blocked = unwritable_outputs(layout, entries)
    if blocked:
        more = f" and {len(blocked) - 3} more" if len(blocked) > 3 else ""
        print(f"smartrotor run: error: cannot write {', '.join(map(str, blocked[:3]))}{more} "
              f"(read-only or not yours): the run writes its outputs to {layout.processed} and "
              f"{layout.reports}; make them writable and run again (nothing was run)",
              file=sys.stderr)
        return 2
    logs = layout.processed / "logs"
    logs.mkdir(parents=True, exist_ok=True)
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    log_path = logs / f"run-{stamp}-{os.getpid()}.log"
    for old in sorted(logs.glob("run-*.log"), key=lambda f: f.stat().st_mtime)[:-(KEEP_LOGS - 1)]:
        old.unlink(missing_ok=True)
    if release_stale_lock(root):
        print("  resuming: removed the lock of an earlier run that did not finish")
    remove_stale_temporaries(layout.processed, layout.reports)
    force = [] if has_run_records(root, layout.processed) else ["--forceall"]
    if force:
        print(f"  no record of earlier runs in {root / '.snakemake'}: every output is made again "
              f"(the outputs in {layout.processed} cannot be checked against their inputs)")
    if not force:
        remake = outputs_to_remake(root, layout, entries)
        for path, why in remake[:5]:
            print(f"  made again: {path}: {why}")
        if len(remake) > 5:
            print(f"  made again: {len(remake) - 5} more output(s) of the same kind")
        if remake:
            force = ["--forcerun", *(str(p) for p, _ in remake)]
    # (--forcerun takes every word up to the next option: it comes before the others)
    cmd = [_snakemake(), *force, "--cores", str(args.cores), "--rerun-incomplete",
           "--keep-going", "--rerun-triggers", "mtime", "params", "input", "code",
           *args.snakemake_args]
    names = [e.name for e in entries]
    print(f"smartrotor: {len(names)} campaign folder(s) in {layout.raw}; log {log_path}")
    progress = Progress()
    with open(log_path, "w", encoding="utf8") as log:
        log.write(" ".join(cmd) + "\n")
        # unbuffered: the stage lines (and the log) follow the jobs as they finish
        env = {**os.environ, "PYTHONUNBUFFERED": "1"}
        proc = subprocess.Popen(cmd, cwd=root, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True, bufsize=1, env=env)
        try:
            assert proc.stdout is not None
            for line in proc.stdout:
                log.write(line)
                log.flush()
                progress.feed(line)
            code = proc.wait()
        except KeyboardInterrupt:
            proc.wait()
            progress.close()
            print("\nsmartrotor: interrupted; run `make run` again to finish (it resumes)")
            return 130
    progress.close()
    if progress.nothing_to_do and not progress.errors:
        print("  up to date: nothing to do")
    text, any_failed = run_summary(layout, names, str(log_path))
    if code == 0 and progress.errors:
        code = 1            # a job that could not even be planned: not "up to date"
    if code != 0:
        print("smartrotor: the run stopped on an internal error (below): the outputs that the "
              "failed jobs and those after them would have made are from an earlier run; do "
              "not use them until `make run` ends without an error")
    print(text)
    if code != 0:
        rules = ", ".join(sorted(set(progress.errors))) or "snakemake"
        print(f"smartrotor: pipeline error in {rules} (an internal error, not bad data); "
              f"see {log_path}", file=sys.stderr)
        return 1
    if args.strict and any_failed:
        print("smartrotor: STRICT: some campaigns or records failed (listed above)",
              file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
