#!/usr/bin/env python3
"""Fault injection: runs a scene to its end once, then again and again killed at random moments
(SIGKILL, as a crash or a reboot would; or SIGTERM, as a scheduler would) and resumed with
`mixsph run --resume` until it finishes, and checks each finished run against the first: every
frame byte for byte, every stats.csv row but for its timings (ms_* columns).

    scripts/kill_resume.py --trials 20 [--scene scenes/filtration_small.json] [--steps 600]

Prints one line per trial and the count of bit-identical runs; exits 1 if any differs."""

import argparse
import csv
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time


def stats_without_times(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    keep = [i for i, name in enumerate(rows[0]) if not name.startswith("ms_")]
    return [[r[i] for i in keep] for r in rows]


def same_run(a, b):
    fa, fb = sorted(os.listdir(os.path.join(a, "frames"))), sorted(os.listdir(os.path.join(b, "frames")))
    if fa != fb:
        return f"frame files differ ({len(fa)} against {len(fb)})"
    for name in fa:
        with open(os.path.join(a, "frames", name), "rb") as x, open(os.path.join(b, "frames", name), "rb") as y:
            if x.read() != y.read():
                return f"{name} differs"
    if stats_without_times(os.path.join(a, "stats.csv")) != stats_without_times(os.path.join(b, "stats.csv")):
        return "stats.csv differs"
    return None


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--binary", default=os.path.join(here, "..", "build", "mixsph"))
    p.add_argument("--scene", default=os.path.join(here, "..", "scenes", "filtration_small.json"))
    p.add_argument("--steps", type=int, default=600)
    p.add_argument("--checkpoint-steps", type=int, default=50, help="steps between checkpoints")
    p.add_argument("--frame-steps", type=int, default=20, help="steps between frames")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--trials", type=int, default=10)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--keep", help="folder to keep the runs in (default: a temporary one, removed)")
    a = p.parse_args()
    rng = random.Random(a.seed)

    work = a.keep or tempfile.mkdtemp(prefix="mixsph-kill-resume-")
    os.makedirs(work, exist_ok=True)
    probe = os.path.join(work, "probe")  # one step, for the scene's time step
    subprocess.run([a.binary, "run", a.scene, "-o", probe, "--steps", "1", "-q"], check=True)
    with open(os.path.join(probe, "summary.json")) as f:
        dt = json.load(f)["derived"]["time_step"]
    shutil.rmtree(probe)
    common = ["--steps", str(a.steps), "-q", "--format", "ply,vtu",
              "--checkpoint-every", repr((a.checkpoint_steps + 0.3) * dt),
              "--set", f"time.frame_rate={1.0 / (a.frame_steps * dt)!r}"]

    reference = os.path.join(work, "reference")
    shutil.rmtree(reference, ignore_errors=True)
    start = time.time()
    subprocess.run([a.binary, "run", a.scene, "-o", reference, "--threads", "1"] + common, check=True)
    whole = time.time() - start
    frames = len(os.listdir(os.path.join(reference, "frames"))) // 2  # ply and vtu
    print(f"reference: {a.steps} steps, {frames} frames in {whole:.1f} s")

    identical = kills = resumes = 0
    for trial in range(a.trials):
        out = os.path.join(work, f"trial_{trial:03d}")
        shutil.rmtree(out, ignore_errors=True)
        command = [a.binary, "run", a.scene, "-o", out, "--threads", str(a.threads)] + common
        events = []
        while True:
            proc = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            # Kill in two of three attempts, at a random step: once a random frame still to come
            # is written, and up to a frame's time after it (the machine's load does not matter).
            if rng.random() < 2 / 3:
                target = rng.randint(1, frames - 1)
                path = os.path.join(out, "frames", f"frame_{target:05d}.ply")
                while proc.poll() is None and not os.path.exists(path):
                    time.sleep(0.002)
                time.sleep(rng.uniform(0, whole / frames))
                how = signal.SIGKILL if rng.random() < 0.75 else signal.SIGTERM
                if proc.poll() is None:
                    proc.send_signal(how)
                    kills += 1
                    events.append(f"{'KILL' if how == signal.SIGKILL else 'TERM'}@frame{target}")
            _, err = proc.communicate()
            if proc.returncode == 0:
                break
            if proc.returncode not in (-signal.SIGKILL, 130, 2):
                print(f"trial {trial}: exit {proc.returncode}: {err.decode()}")
                return 1
            checkpoints = os.path.join(out, "checkpoints")
            if os.path.isdir(checkpoints) and os.listdir(checkpoints):
                command = [a.binary, "run", "--resume", out, "--threads", str(rng.choice([1, 2]))]
                resumes += 1
                newest = sorted(os.listdir(checkpoints))[-1]
                events.append(f"resume@{int(newest.split('_')[1].split('.')[0])}")
            else:
                events.append("restart")  # killed before its first checkpoint: start over
        verdict = same_run(reference, out)
        identical += verdict is None
        print(f"trial {trial}: {' '.join(events) or 'not killed'}: {verdict or 'bit-identical'}")
    print(f"{identical} of {a.trials} runs bit-identical to the uninterrupted one ({kills} kills, {resumes} resumes)")
    if not a.keep:
        shutil.rmtree(work)
    return 0 if identical == a.trials else 1


if __name__ == "__main__":
    sys.exit(main())
