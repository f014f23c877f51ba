"""The README's Python example runs as written."""
import os
import re
import subprocess
import sys

from conftest import SOURCE_DIR


def test_readme_python_example(tmp_path, python_env):
    with open(os.path.join(SOURCE_DIR, "README.md")) as f:
        readme = f.read()
    section = readme[readme.index("## Python"):]
    example = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    done = subprocess.run([sys.executable, "-c", example], cwd=tmp_path, env=python_env,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().splitlines()[-1] == "True"
    assert len((tmp_path / "mug_grasps.jsonl").read_text().splitlines()) == 5
