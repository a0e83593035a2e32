"""Runs the h5py example of docs/RUN_FILE.md on a run file: the first ```python block.

Usage: /usr/bin/python3 run_doc_example.py RUN_FILE.md RUN.h5
"""
import re
import sys

text = open(sys.argv[1], encoding="utf-8").read()
blocks = re.findall(r"```python\n(.*?)```", text, re.S)
if not blocks:
    sys.exit("no python example in " + sys.argv[1])
sys.argv = [sys.argv[1], sys.argv[2]]
exec(compile(blocks[0], "RUN_FILE.md example", "exec"), {"__name__": "__main__"})
