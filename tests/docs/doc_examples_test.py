#!/usr/bin/env python3
"""Runs the command and JSON examples of README.md and docs/*.md against the real binaries.

Usage: doc_examples_test.py --source DIR --bin DIR

What is run, so that an example cannot drift from the program:
- Every ```sh block: each command (over several lines after a backslash or in an open quote) that starts with
  `build/bin/` or `curl`, in order, in one scratch folder, through bash. `build/bin/` is this
  build's bin folder; `localhost:8420` is a somaplan-daemon this test starts on a free port
  (a `build/bin/somaplan-daemon ... &` line is not run: that daemon stands in for it).
  Placeholders take the values of the last job submitted (`POST /v1/jobs`; the test waits for it
  to end): `ID` and `j_8f3c...` its id, `PLAN_ID` and `p_41aa...` its first plan,
  `5b0e...` its shape hash. `my.txt` is the README's layered-text example.
  A command must exit 0 (curl runs with --fail: an HTTP error fails it). A comment that follows a
  command and shows JSON (`# {"id": ...}`) names keys the command's output must have; a
  trailing comment that starts with a number (`# 11520 (...)`) is a figure the output must show.
- Every ```json block of docs/input-formats.md: one example per line. Shapes are solved by the
  CLI; part sets are read by the CLI (`--parts-file`) and sent inside a job (`"parts": ...`);
  each must be accepted (a volume that does not match the test's shape is the one allowed
  refusal: `volume_mismatch`).
- Every binary's --help: a daemon address it shows uses the daemon's port, 8420.

Markers (an HTML comment on the line before a block's opening fence, invisible when rendered):
  <!-- doc-test: skip REASON -->       the block is not run (REASON says why, e.g. a real robot)
  <!-- doc-test: status N -->          HTTP status N (besides 2xx) is expected in this block
"""
import argparse
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request

FAILURES = []


def fail(where, what):
    FAILURES.append(f"{where}: {what}")
    print(f"FAIL {where}: {what}", flush=True)


def blocks(path):
    """Yields (language, first line number, lines, markers) of each fenced block."""
    lines = open(path, encoding="utf-8").read().split("\n")
    i = 0
    while i < len(lines):
        m = re.match(r"^\s*```(\w*)\s*$", lines[i])
        if not m:
            i += 1
            continue
        markers = {}
        j = i - 1
        while j >= 0 and lines[j].strip().startswith("<!-- doc-test:"):
            k = re.match(r"<!-- doc-test: (\w+) ?(.*?) -->", lines[j].strip())
            if k:
                markers.setdefault(k.group(1), []).append(k.group(2))
            j -= 1
        start = i + 1
        i += 1
        body = []
        while i < len(lines) and not re.match(r"^\s*```\s*$", lines[i]):
            body.append(lines[i])
            i += 1
        i += 1
        yield m.group(1), start, body, markers


def commands(body):
    """Yields (command, trailing comment, following comment lines). A command goes on over the
    next line after a trailing backslash or while a quote is open."""
    out = []
    pending = ""
    for line in body:
        s = line.strip()
        if pending:
            pending += " " + s
        elif not s:
            continue
        elif s.startswith("#"):
            if out:
                out[-1][1].append(s.lstrip("#").strip())
            continue
        else:
            pending = s
        if pending.endswith("\\"):
            pending = pending[:-1].rstrip()
            continue
        if open_quote(pending):
            continue
        out.append([pending, []])
        pending = ""
    for cmd, notes in out:
        code, comment = split_comment(cmd)
        yield code.strip(), comment, notes


def open_quote(cmd):
    quote = None
    for ch in cmd:
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and quote is None:
            break
    return quote is not None


def split_comment(cmd):
    """The command and its trailing `# ...` comment (outside quotes)."""
    quote = None
    for i, ch in enumerate(cmd):
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and i > 0 and cmd[i - 1] == " ":
            return cmd[:i], cmd[i + 1:].strip()
    return cmd, ""


def json_keys(value, into):
    if isinstance(value, dict):
        for k, v in value.items():
            into.add(k)
            json_keys(v, into)
    elif isinstance(value, list):
        for v in value:
            json_keys(v, into)
    return into


class Daemon:
    def __init__(self, bindir, work):
        self.port_file = os.path.join(work, "port")
        self.log = open(os.path.join(work, "daemon.log"), "w")
        self.proc = subprocess.Popen(
            [os.path.join(bindir, "somaplan-daemon"), "--port", "0", "--port-file", self.port_file,
             "--data-dir", os.path.join(work, "data"), "--log-level", "warn"],
            stdout=self.log, stderr=subprocess.STDOUT)
        for _ in range(200):
            if os.path.exists(self.port_file):
                break
            time.sleep(0.05)
        self.port = int(open(self.port_file).read())

    def get(self, path):
        with urllib.request.urlopen(f"http://127.0.0.1:{self.port}{path}", timeout=30) as r:
            return json.loads(r.read())

    def post(self, path, body):
        req = urllib.request.Request(f"http://127.0.0.1:{self.port}{path}", method="POST",
                                     data=json.dumps(body).encode(),
                                     headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=30) as r:
                return r.status, json.loads(r.read())
        except urllib.error.HTTPError as e:
            return e.code, json.loads(e.read() or b"{}")

    def wait_job(self, job_id):
        for _ in range(600):
            j = self.get(f"/v1/jobs/{job_id}")
            if j.get("state") in ("succeeded", "no_plan", "bored", "failed", "cancelled"):
                return j
            time.sleep(0.1)
        raise RuntimeError(f"job {job_id} did not end")

    def stop(self):
        self.proc.terminate()
        self.proc.wait(timeout=30)


def run_sh_block(where, body, markers, ctx):
    statuses = set(markers.get("status", []))
    for cmd, comment, notes in commands(body):
        if not (cmd.startswith("build/bin/") or cmd.startswith("curl")):
            continue
        if cmd.startswith("build/bin/somaplan-daemon") and cmd.endswith("&"):
            continue
        line = cmd
        line = line.replace("build/bin/", ctx["bin"] + "/")
        line = line.replace("localhost:8420", f"127.0.0.1:{ctx['daemon'].port}")
        for name, value in ctx["placeholders"].items():
            if value:
                line = re.sub(r"(?<![\w.])" + re.escape(name) + r"(?![\w])", value, line)
        if line.startswith("curl"):
            line = "curl -w '\\n%{http_code}' " + line[len("curl"):]
        res = subprocess.run(["bash", "-c", line], cwd=ctx["work"], capture_output=True,
                             text=True, timeout=300)
        out = res.stdout
        status = None
        if cmd.startswith("curl"):
            out, _, status = out.rpartition("\n")
            if "-o " in cmd:
                out = ""
            if not (status.startswith("2") or status in statuses):
                fail(where, f"`{cmd}` answered HTTP {status}: {out[:300]}")
                continue
        if res.returncode != 0:
            fail(where, f"`{cmd}` exited {res.returncode}: {res.stderr.strip()[:300]}")
            continue
        print(f"ok   {where}: {cmd}", flush=True)
        parsed = None
        try:
            parsed = json.loads(out) if out.strip() else None
        except ValueError:
            pass
        # A submitted job: wait for it and take its values for the placeholders.
        if re.search(r"-X POST\s+\S*/v1/jobs\b", cmd) and isinstance(parsed, dict) and "id" in parsed:
            job = ctx["daemon"].wait_job(parsed["id"])
            plan = (job.get("plans") or [""])[0]
            for n in ("ID", "j_8f3c..."):
                ctx["placeholders"][n] = parsed["id"]
            for n in ("PLAN_ID", "p_41aa..."):
                ctx["placeholders"][n] = plan
            ctx["placeholders"]["5b0e..."] = parsed.get("shape_hash", "")
        # Keys a following comment shows.
        shown = " ".join(n for n in notes if n.startswith("{") or n.startswith('"'))
        if shown:
            want = set(re.findall(r'"(\w+)"\s*:', shown))
            have = json_keys(parsed, set()) if parsed is not None else set()
            missing = sorted(want - have)
            if missing:
                fail(where, f"`{cmd}`: output lacks the keys the doc shows: {missing}")
        # A figure the trailing comment gives.
        m = re.match(r"^(\d+)\b", comment)
        if m and not re.search(r"\b" + m.group(1) + r"\b", out):
            fail(where, f"`{cmd}`: the doc says {m.group(1)}, the output is {out.strip()[:200]}")


def run_json_block(where, body, ctx):
    for n, line in enumerate(body):
        s = line.strip()
        if not s:
            continue
        try:
            value = json.loads(s)
        except ValueError as e:
            fail(f"{where}+{n}", f"not JSON: {e}")
            continue
        path = os.path.join(ctx["work"], "example.json")
        with open(path, "w") as f:
            f.write(s)
        is_shape = isinstance(value, dict) and "cells" in value
        somaplan = os.path.join(ctx["bin"], "somaplan")
        if is_shape:
            res = subprocess.run([somaplan, "solve", "--shape-file", path, "--parts-file",
                                  ctx["bar_parts"], "--count"], capture_output=True, text=True)
            ok = res.returncode in (0, 1) or "but the parts have" in res.stderr
        else:
            res = subprocess.run([somaplan, "solve", "--shape-file", ctx["unit_shape"],
                                  "--parts-file", path, "--count"], capture_output=True, text=True)
            ok = res.returncode in (0, 1) or "but the parts have" in res.stderr
            status, answer = ctx["daemon"].post(
                "/v1/jobs", {"shape": {"cells": [[0, 0, 0]]}, "parts": value})
            code = answer.get("error", {}).get("code") if isinstance(answer, dict) else None
            if not (200 <= status < 300 or code == "volume_mismatch"):
                fail(f"{where}+{n}", f"inside a job, {s} is refused: {status} {answer}")
                continue
        if not ok:
            fail(f"{where}+{n}", f"the CLI refuses {s}: {res.stderr.strip()[:300]}")
        else:
            print(f"ok   {where}+{n}: {s[:60]}", flush=True)


def check_help_ports(ctx):
    for exe in ("somaplan", "somaplan-daemon", "somaplan-client", "adept-sim"):
        path = os.path.join(ctx["bin"], exe)
        if not os.path.exists(path):
            continue
        res = subprocess.run([path, "--help"], capture_output=True, text=True)
        for port in re.findall(r"(?:localhost|127\.0\.0\.1):(\d+)", res.stdout + res.stderr):
            if port != "8420":
                fail(f"{exe} --help", f"shows a daemon address on port {port}, not 8420")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source", required=True)
    ap.add_argument("--bin", required=True)
    args = ap.parse_args()
    work = tempfile.mkdtemp(prefix="somaplan-doc-test-")
    docs = [os.path.join(args.source, "README.md")] + sorted(
        os.path.join(args.source, "docs", f) for f in os.listdir(os.path.join(args.source, "docs"))
        if f.endswith(".md"))
    ctx = {"bin": os.path.abspath(args.bin), "work": work, "placeholders": {}}
    # my.txt: the README's layered-text example (the one plain block that is a shape).
    for lang, _, body, _ in blocks(docs[0]):
        if lang in ("", "text") and body and all(re.fullmatch(r"[#.A-Za-z]*", l.strip()) for l in body):
            with open(os.path.join(work, "my.txt"), "w") as f:
                f.write("\n".join(l.strip() for l in body) + "\n")
            break
    ctx["unit_shape"] = os.path.join(work, "unit.json")
    with open(ctx["unit_shape"], "w") as f:
        f.write('{"cells": [[0,0,0]]}')
    ctx["bar_parts"] = os.path.join(work, "bar_parts.json")
    with open(ctx["bar_parts"], "w") as f:
        f.write('{"parts": {"bar": [[0,0,0],[1,0,0],[2,0,0]]}}')
    ctx["daemon"] = Daemon(ctx["bin"], work)
    try:
        for doc in docs:
            name = os.path.relpath(doc, args.source)
            for lang, start, body, markers in blocks(doc):
                where = f"{name}:{start}"
                if "skip" in markers:
                    print(f"skip {where}: {markers['skip'][0]}", flush=True)
                    continue
                if lang == "sh":
                    run_sh_block(where, body, markers, ctx)
                elif lang == "json" and name == os.path.join("docs", "input-formats.md"):
                    run_json_block(where, body, ctx)
        check_help_ports(ctx)
    finally:
        ctx["daemon"].stop()
    if FAILURES:
        print(f"\n{len(FAILURES)} doc example(s) do not run as written:", file=sys.stderr)
        for f in FAILURES:
            print("  " + f, file=sys.stderr)
        print(f"(scratch folder kept: {work})", file=sys.stderr)
        return 1
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
