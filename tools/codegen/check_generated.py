#!/usr/bin/env python3
"""Fail if any committed generated source differs from what its generator produces now.

Each generator is run with --out into a temporary directory; the result is compared byte for byte
with the committed file. CI runs this through ctest (test codegen_up_to_date).
"""
import difflib
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# (generator script, generated file), both relative to the repository root.
GENERATORS = [
    ("tools/codegen/sdp_codegen.py", "src/sdp/sdp_tables_generated.c"),
    ("tools/codegen/gp3p_codegen.py", "src/gp3p/gp3p_pep14_generated.c"),
    ("tools/codegen/octic_codegen.py", "src/gp3p/quadrics_octic_generated.c"),
    ("tools/codegen/octic_kat_codegen.py", "tests/c/octic_kat_generated.h"),
]


def main():
    failed = 0
    with tempfile.TemporaryDirectory() as tmp:
        for script, output in GENERATORS:
            fresh = os.path.join(tmp, os.path.basename(output))
            subprocess.run([sys.executable, os.path.join(ROOT, script), "--out", fresh], check=True, cwd=ROOT)
            with open(os.path.join(ROOT, output)) as f:
                committed = f.read()
            with open(fresh) as f:
                regenerated = f.read()
            if committed != regenerated:
                failed += 1
                diff = difflib.unified_diff(committed.splitlines(), regenerated.splitlines(),
                                            output, "regenerated", lineterm="", n=1)
                print("\n".join(list(diff)[:40]))
                print(f"FAIL {output} differs from the output of {script}")
            else:
                print(f"ok   {output} == {script}")
    print(f"{len(GENERATORS) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
