#!/usr/bin/env python3
"""Every subcommand's --help is complete: each option has a description that
says its default (and the subcommand's exit status where it has one).

check_help.py REEMVS"""
import re
import subprocess
import sys

REEMVS = sys.argv[1]
EXPECTED = {"run": ["--set", "--out", "--video", "--perception", "--duration", "--seed", "--quiet", "--no-plots", "--force"],
            "check": ["--set"],
            "bench": ["--duration", "--repeat", "--json", "--set"],
            "sweep": ["--out", "--jobs", "--perception", "--set", "--seed", "--emit-jobs", "--raster-threads", "--quiet"],
            "calibrate-ideal": ["--period", "--out"],
            "columns": ["--markdown"],
            "compare": ["--out", "--no-plots"],
            "report": ["--no-plots", "--against", "--video-failures"]}
for sub, options in EXPECTED.items():
    text = subprocess.run([REEMVS, sub, "--help"], capture_output=True, text=True, check=True).stdout
    # Option entries: a line starting with the flag, the description on it or on the next line.
    entries = re.split(r"\n(?=  -)", text.split("Options:", 1)[1])
    for opt in options:
        entry = next((e for e in entries if re.match(rf"\s*(-\w,)?{opt}\b", e.strip())), None)
        assert entry is not None, f"{sub} --help lacks {opt}:\n{text}"
        assert "default" in entry, f"{sub} --help: {opt} says no default: {entry!r}"
    if sub in ("run", "check", "sweep"):
        assert "Exit status" in text, f"{sub} --help says no exit status"
print("help: every option of", ", ".join(EXPECTED), "documented with its default")
