"""The worked example of docs/python.md runs as written (so that it cannot rot)."""
import os
import re
import shutil


def test_the_worked_example_runs(tmp_path, source_dir, monkeypatch, capsys):
    with open(os.path.join(source_dir, "docs", "python.md")) as f:
        blocks = re.findall(r"```python\n(.*?)```", f.read(), re.S)
    assert blocks, "docs/python.md has no python block"
    # From the repository's root, as the text says; the figure goes to the temporary folder.
    shutil.copytree(os.path.join(source_dir, "configs"), tmp_path / "configs")
    monkeypatch.chdir(tmp_path)
    for block in blocks:
        exec(compile(block, "docs/python.md", "exec"), {})
    assert (tmp_path / "python_example.png").exists()
    assert "first alarm at execution 25, wear there 20.0; raw alarms: 0" in capsys.readouterr().out
