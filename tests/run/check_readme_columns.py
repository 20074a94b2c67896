#!/usr/bin/env python3
"""The README's table of trace.csv's columns is the one `reemvs columns
--markdown` makes from their definition (visitTraceRow), each name once.
(That the header and the rows follow the same definition is check_outputs.py's.)

check_readme_columns.py REEMVS README.md"""
import re
import subprocess
import sys

REEMVS, README = sys.argv[1], sys.argv[2]
generated = subprocess.run([REEMVS, "columns", "--markdown"], capture_output=True, text=True, check=True).stdout
with open(README, encoding="utf-8") as f:
    text = f.read()
m = re.search(r"<!-- trace-columns[^>]*-->\n(.*?)<!-- /trace-columns -->", text, re.S)
assert m, "README.md has no <!-- trace-columns --> block"
assert m.group(1) == generated, ("README.md's trace column table differs from `reemvs columns --markdown`: "
                                 "paste the command's output between the markers")
names = [line.split("`")[1] for line in generated.splitlines()[2:]]
assert len(names) == len(set(names)) and "time" in names and "q_true_<joint>" in names, names
print(f"README's trace column table: {len(names)} entries, as generated")
